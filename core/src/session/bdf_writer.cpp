#include "sabci/session/bdf_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "common/fixed_number.hpp"
#include "sabci/common/log.hpp"

namespace sabci::session {

namespace {

constexpr int kDigitalMin = -8388608, kDigitalMax = 8388607;

// An EDF header field: ASCII, left-justified, space-padded to `width`.
void field(std::string& h, const std::string& value, std::size_t width) {
  std::string v = value.substr(0, width);
  for (char& c : v)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '_';
  h += v;
  h.append(width - v.size(), ' ');
}

// A number in at most 8 characters (EDF fields are 8 wide).
std::string number8(double v) {
  for (int decimals = 6; decimals >= 0; --decimals)
    if (std::string t = fixedTrimmed(v, decimals); t.size() <= 8) return t;
  return std::to_string(static_cast<long long>(v)).substr(0, 8);
}

std::string seconds(double v) { return fixedTrimmed(v, 6); }

const char* kMonths[] = {"JAN", "FEB", "MAR", "APR", "MAY", "JUN", "JUL", "AUG", "SEP", "OCT", "NOV", "DEC"};

}  // namespace

std::string encodeTal(double onset_s, double duration_s, const std::string& text) {
  std::string t = (onset_s >= 0 ? "+" : "") + seconds(onset_s);
  if (duration_s > 0) t += '\x15' + seconds(duration_s);
  t += '\x14';
  for (char c : text) t += (c == '\x14' || c == '\x15' || c == '\0') ? ' ' : c;
  t += '\x14';
  t += '\0';
  return t;
}

Result<std::unique_ptr<BdfWriter>> BdfWriter::create(const std::filesystem::path& file,
                                                     std::vector<BdfChannel> channels, double rate_hz,
                                                     BdfHeaderInfo info) {
  const double per = rate_hz * info.record_s;
  if (info.annotation_samples < 32 || info.annotation_samples > 65536)
    return makeError(ErrorCode::kBadInput, "BDF: the annotation signal needs 32..65536 samples a record");
  if (channels.empty() || per < 1 || std::abs(per - std::round(per)) > 1e-9)
    return makeError(ErrorCode::kBadInput, "BDF: a record must hold a whole number of samples of at least one channel");
  std::unique_ptr<BdfWriter> w(new BdfWriter());
  w->file_ = file;
  w->channels_ = std::move(channels);
  w->info_ = info;
  w->per_record_ = static_cast<std::size_t>(std::llround(per));
  const std::size_t ns = w->channels_.size() + 1;
  w->f_ = std::fopen(file.c_str(), "wb");
  if (!w->f_) return makeError(ErrorCode::kIo, "cannot create " + file.string() + ": " + std::strerror(errno));

  const std::tm& t = info.start;
  char date[32], time[32], startdate[48];
  std::snprintf(date, sizeof date, "%02d.%02d.%02d", t.tm_mday, t.tm_mon + 1, t.tm_year % 100);
  std::snprintf(time, sizeof time, "%02d.%02d.%02d", t.tm_hour, t.tm_min, t.tm_sec);
  std::snprintf(startdate, sizeof startdate, "Startdate %02d-%s-%04d", t.tm_mday, kMonths[t.tm_mon % 12],
                t.tm_year + 1900);
  std::string h;
  h += '\xFF';
  field(h, "BIOSEMI", 7);
  field(h, info.patient, 80);
  field(h, std::string(startdate) + " " + info.recording_tail, 80);
  field(h, date, 8);
  field(h, time, 8);
  field(h, std::to_string(256 * (ns + 1)), 8);
  field(h, "BDF+C", 44);
  field(h, "-1", 8);  // number of data records: unknown while recording
  field(h, number8(info.record_s), 8);
  field(h, std::to_string(ns), 4);
  auto each = [&](auto value, std::size_t width) {
    for (const auto& c : w->channels_) field(h, value(c), width);
  };
  each([](const BdfChannel& c) { return c.label; }, 16);
  field(h, "BDF Annotations", 16);
  each([](const BdfChannel& c) { return c.transducer; }, 80);
  field(h, "", 80);
  each([](const BdfChannel& c) { return c.unit; }, 8);
  field(h, "", 8);
  each([](const BdfChannel& c) { return number8(c.physical_min); }, 8);
  field(h, "-1", 8);
  each([](const BdfChannel& c) { return number8(c.physical_max); }, 8);
  field(h, "1", 8);
  each([](const BdfChannel&) { return std::to_string(kDigitalMin); }, 8);
  field(h, std::to_string(kDigitalMin), 8);
  each([](const BdfChannel&) { return std::to_string(kDigitalMax); }, 8);
  field(h, std::to_string(kDigitalMax), 8);
  each([](const BdfChannel& c) { return c.prefiltering; }, 80);
  field(h, "", 80);
  each([&](const BdfChannel&) { return std::to_string(w->per_record_); }, 8);
  field(h, std::to_string(info.annotation_samples), 8);
  each([](const BdfChannel&) { return std::string(); }, 32);
  field(h, "", 32);
  if (std::fwrite(h.data(), 1, h.size(), w->f_) != h.size() || std::fflush(w->f_) != 0)
    return makeError(ErrorCode::kIo, "cannot write " + file.string());

  for (const auto& c : w->channels_) {
    // EDF: physical = (digital - dmin) * gain + pmin, stored with the header's rounded numbers.
    const double pmin = std::stod(number8(c.physical_min)), pmax = std::stod(number8(c.physical_max));
    const double gain = (pmax - pmin) / (double(kDigitalMax) - kDigitalMin);
    w->gain_.push_back(gain);
    w->offset_.push_back(pmin - gain * kDigitalMin);
  }
  w->buffer_.resize(w->per_record_ * w->channels_.size());
  w->record_.resize(3 * (w->per_record_ * w->channels_.size() + static_cast<std::size_t>(info.annotation_samples)));
  return w;
}

BdfWriter::~BdfWriter() {
  if (f_) (void)close();
}

void BdfWriter::annotate(double onset_s, double duration_s, const std::string& text) {
  // A TAL must fit one record's annotation signal beside the time-keeping TAL: a longer text is
  // split into TALs of the same onset (readers list them as consecutive annotations).
  const std::size_t capacity = 3 * static_cast<std::size_t>(info_.annotation_samples);
  const std::size_t keeping = ("+" + seconds(1e7) + "\x14\x14").size() + 1;  // the largest time-keeping TAL
  const std::size_t empty = encodeTal(onset_s, duration_s, "").size();
  if (capacity <= keeping + empty) return;  // create() refuses such a header; nothing could be written
  // pieces of at most 500 bytes: EDFlib (and readers like it) keep 512 characters of each
  const std::size_t room = std::min<std::size_t>(500, capacity - keeping - empty);
  std::size_t at = 0;
  do {
    std::size_t n = std::min(room, text.size() - at);
    // never cut a UTF-8 character in two
    while (n > 0 && at + n < text.size() && (static_cast<unsigned char>(text[at + n]) & 0xC0) == 0x80) --n;
    if (n == 0 && at < text.size()) n = std::min(room, text.size() - at);
    annotations_.push_back(encodeTal(onset_s, duration_s, text.substr(at, n)));
    at += n;
  } while (at < text.size());
}

Status BdfWriter::write(const float* data, std::size_t samples) {
  if (!f_) return makeError(ErrorCode::kIo, "BDF writer closed");
  const std::size_t nc = channels_.size();
  for (std::size_t s = 0; s < samples; ++s) {
    std::memcpy(&buffer_[filled_ * nc], data + s * nc, nc * sizeof(float));
    ++samples_;
    if (++filled_ == per_record_) {
      if (auto st = writeRecord(); !st) return st;
      filled_ = 0;
    }
  }
  return {};
}

Status BdfWriter::writeRecord() {
  const std::size_t nc = channels_.size();
  unsigned char* out = record_.data();
  for (std::size_t c = 0; c < nc; ++c)  // a record holds each signal's samples in turn
    for (std::size_t s = 0; s < per_record_; ++s) {
      const float x = buffer_[s * nc + c];
      std::int32_t v;
      if (std::isfinite(x)) {
        const double d = std::round((x - offset_[c]) / gain_[c]);
        v = static_cast<std::int32_t>(std::clamp(d, double(kDigitalMin), double(kDigitalMax)));
      } else {  // the format has no NaN: +inf the top, -inf and NaN the bottom of the range, counted
        v = x > 0 ? kDigitalMax : kDigitalMin;
        ++nonfinite_;
      }
      *out++ = static_cast<unsigned char>(v & 0xFF);
      *out++ = static_cast<unsigned char>((v >> 8) & 0xFF);
      *out++ = static_cast<unsigned char>((v >> 16) & 0xFF);
    }
  // The annotation signal: the time-keeping TAL, then as many waiting annotations as fit.
  const std::size_t capacity = 3 * static_cast<std::size_t>(info_.annotation_samples);
  std::string tal = "+" + seconds(static_cast<double>(records_) * info_.record_s) + "\x14\x14";
  tal += '\0';
  while (!annotations_.empty() && tal.size() + annotations_.front().size() <= capacity) {
    tal += annotations_.front();
    annotations_.pop_front();
  }
  std::memset(out, 0, capacity);
  std::memcpy(out, tal.data(), std::min(tal.size(), capacity));
  if (std::fwrite(record_.data(), 1, record_.size(), f_) != record_.size() || std::fflush(f_) != 0)
    return makeError(ErrorCode::kIo, "cannot write " + file_.string() + ": " + std::strerror(errno));
  ++records_;
  // on the disk, not only in the page cache, every sync_every records (a power cut loses at most that)
  if (info_.sync_every_records > 0 && records_ % info_.sync_every_records == 0) ::fsync(::fileno(f_));
  return {};
}

Status BdfWriter::close() {
  if (!f_) return {};
  Status st;
  // The last partial second is written too, padded with zeros, and so are records of padding
  // for annotations still waiting, so none is lost; one annotation says where the real samples
  // end (durationS() gives it for the sidecar).
  if (filled_ > 0 || !annotations_.empty())
    annotate(durationS(), 0, "recording ends (the rest of this record is padding)");
  const std::size_t nc = channels_.size();
  for (int extra = 0; (filled_ > 0 || !annotations_.empty()) && extra < 1000 && st; ++extra) {
    std::fill(buffer_.begin() + static_cast<std::ptrdiff_t>(filled_ * nc), buffer_.end(), 0.0f);
    if (auto w = writeRecord(); !w) st = w;
    padded_ += per_record_ - filled_;
    filled_ = 0;
  }
  std::string n;
  field(n, std::to_string(records_), 8);
  if (std::fseek(f_, 236, SEEK_SET) != 0 || std::fwrite(n.data(), 1, 8, f_) != 8)
    st = makeError(ErrorCode::kIo, "cannot finish " + file_.string());
  if (std::fflush(f_) != 0 || ::fsync(::fileno(f_)) != 0)
    if (st) st = makeError(ErrorCode::kIo, "cannot sync " + file_.string() + ": " + std::strerror(errno));
  if (std::fclose(f_) != 0 && st) st = makeError(ErrorCode::kIo, "cannot close " + file_.string());
  f_ = nullptr;
  if (nonfinite_ > 0)
    log::warn("session", file_.filename().string(), ": ", nonfinite_,
              " NaN/infinite sample(s) written as the ends of the range");
  return st;
}

void BdfWriter::keepAtMost(std::int64_t total) {
  const std::int64_t excess = std::min<std::int64_t>(samples_ - total, static_cast<std::int64_t>(filled_));
  if (excess <= 0) return;
  filled_ -= static_cast<std::size_t>(excess);
  samples_ -= excess;
}

double BdfWriter::durationS() const {
  return static_cast<double>(samples_) * info_.record_s / static_cast<double>(per_record_);
}

Result<BdfRepair> repairBdf(const std::filesystem::path& file) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  if (!f) return makeError(ErrorCode::kIo, "cannot open " + file.string());
  char fixed[256];
  if (!f.read(fixed, 256)) return makeError(ErrorCode::kBadInput, file.string() + ": shorter than an EDF header");
  const bool bdf = static_cast<unsigned char>(fixed[0]) == 0xFF;
  auto num = [&](std::size_t at, std::size_t width) {
    return std::strtoll(std::string(fixed + at, width).c_str(), nullptr, 10);
  };
  const std::int64_t header_bytes = num(184, 8), header_records = num(236, 8), ns = num(252, 4);
  if (ns <= 0 || header_bytes != 256 * (ns + 1))
    return makeError(ErrorCode::kBadInput, file.string() + ": header: inconsistent number of signals");
  std::string sig(static_cast<std::size_t>(256 * ns), ' ');
  if (!f.read(sig.data(), static_cast<std::streamsize>(sig.size())))
    return makeError(ErrorCode::kBadInput, file.string() + ": truncated signal header");
  std::int64_t samples = 0;
  const std::size_t spr_at = static_cast<std::size_t>(ns) * (16 + 80 + 8 + 8 + 8 + 8 + 8 + 80);
  for (std::int64_t i = 0; i < ns; ++i)
    samples += std::strtoll(sig.substr(spr_at + 8 * static_cast<std::size_t>(i), 8).c_str(), nullptr, 10);
  const std::int64_t record_bytes = samples * (bdf ? 3 : 2);
  const auto size = static_cast<std::int64_t>(std::filesystem::file_size(file));
  BdfRepair r;
  r.header_records = header_records;
  r.records = record_bytes > 0 ? (size - header_bytes) / record_bytes : 0;
  r.bytes_cut = size - header_bytes - r.records * record_bytes;
  if (r.header_records == r.records && r.bytes_cut == 0) return r;
  std::string n;
  field(n, std::to_string(r.records), 8);
  f.seekp(236);
  f.write(n.data(), 8);
  f.close();
  if (r.bytes_cut)
    std::filesystem::resize_file(file, static_cast<std::uintmax_t>(header_bytes + r.records * record_bytes));
  r.changed = true;
  return r;
}

}  // namespace sabci::session
