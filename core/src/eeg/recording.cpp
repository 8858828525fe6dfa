#include "sabci/eeg/recording.hpp"

#include "sabci/eeg/xdf_file.hpp"

#include <algorithm>
#include <cctype>
#include <biosig.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>

#include "common/parse_number.hpp"
#include "sabci/common/log.hpp"
#include "sabci/eeg/montage.hpp"

namespace sabci::eeg {

std::map<std::string, int> Recording::eventCounts() const {
  std::map<std::string, int> c;
  for (const auto& e : events) ++c[e.label];
  return c;
}

namespace {

Result<std::string> readAll(const std::filesystem::path& file, std::size_t max_bytes = SIZE_MAX) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return makeError(ErrorCode::kIo, "cannot open " + file.string());
  std::string data;
  char buf[1 << 16];
  while (data.size() < max_bytes && in.read(buf, sizeof buf).gcount() > 0)
    data.append(buf, std::min(static_cast<std::size_t>(in.gcount()), max_bytes - data.size()));
  return data;
}

int recordBytes(const Bci2000Header& h) {
  const int bytes = h.data_format == "int32" || h.data_format == "float32" ? 4 : 2;
  return h.source_ch * bytes + h.state_vector_len;
}

}  // namespace

Result<Bci2000Header> parseBci2000Header(std::string_view bytes, const std::string& name) {
  auto bad = [&](int line, const std::string& field, const std::string& problem) -> Error {
    return {ErrorCode::kBadInput, name + ":" + std::to_string(line) + ": " + field + ": " + problem};
  };
  const auto eol = bytes.find('\n');
  std::istringstream fl(std::string(bytes.substr(0, std::min<std::size_t>(eol, 4096))));
  Bci2000Header h;
  std::string key;
  while (fl >> key) {
    std::string value;
    fl >> value;
    auto number = [&](int& out, long long lo, long long hi) -> bool {
      const auto v = parse::integer(value, lo, hi);
      if (v) out = static_cast<int>(*v);
      return v.has_value();
    };
    if (key == "HeaderLen=" && !number(h.header_len, 1, kMaxBci2000HeaderBytes))
      return bad(1, "HeaderLen", "'" + value + "' is not a length in 1.." + std::to_string(kMaxBci2000HeaderBytes));
    if (key == "SourceCh=" && !number(h.source_ch, 1, kMaxBci2000Channels))
      return bad(1, "SourceCh", "'" + value + "' is not a channel count in 1.." + std::to_string(kMaxBci2000Channels));
    if (key == "StatevectorLen=" && !number(h.state_vector_len, 0, kMaxBci2000StateVector))
      return bad(1, "StatevectorLen", "'" + value + "' is not a length in 0.." + std::to_string(kMaxBci2000StateVector));
    if (key == "DataFormat=") {
      if (value != "int16" && value != "int32" && value != "float32") return bad(1, "DataFormat", "'" + value + "' (int16, int32, float32)");
      h.data_format = value;
    }
  }
  if (h.header_len <= 0 || h.source_ch <= 0) return makeError(ErrorCode::kBadInput, name + ":1: not a BCI2000 file");
  if (static_cast<std::size_t>(h.header_len) > bytes.size())
    return bad(1, "HeaderLen", std::to_string(h.header_len) + " is past the end of the file (" + std::to_string(bytes.size()) + " bytes)");
  std::istringstream in(std::string(bytes.substr(0, static_cast<std::size_t>(h.header_len))));
  std::string line;
  std::getline(in, line);
  bool in_states = false;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.rfind("[ State Vector Definition ]", 0) == 0) {
      in_states = true;
      continue;
    }
    if (line.rfind("[", 0) == 0) in_states = false;
    if (in_states) {
      std::istringstream ls(line);
      std::string n, length, value, byte, bit;
      if (!(ls >> n >> length >> value >> byte >> bit)) continue;
      Bci2000Header::State s;
      s.name = n;
      const auto len = parse::integer(length, 1, 32), by = parse::integer(byte, 0, kMaxBci2000StateVector),
                 bi = parse::integer(bit, 0, 7);
      if (!len || !by || !bi) return bad(line_no, "State Vector Definition: " + n, "length 1..32, byte and bit 0..7 expected");
      s.length = static_cast<int>(*len);
      s.byte = static_cast<int>(*by);
      s.bit = static_cast<int>(*bi);
      if (s.byte * 8 + s.bit + s.length > h.state_vector_len * 8)
        return bad(line_no, "State Vector Definition: " + n,
                   "bits " + std::to_string(s.byte * 8 + s.bit) + ".." + std::to_string(s.byte * 8 + s.bit + s.length - 1) +
                       " lie outside the state vector of " + std::to_string(h.state_vector_len) + " bytes");
      h.states.push_back(s);
    } else if (const auto at = line.find("ChannelNames="); at != std::string::npos) {
      std::istringstream ls(line.substr(at + 13));
      std::string count;
      ls >> count;
      const auto n = parse::integer(count, 0, kMaxBci2000Channels);
      if (!n) return bad(line_no, "ChannelNames", "'" + count.substr(0, 32) + "' is not a count in 0.." + std::to_string(kMaxBci2000Channels));
      h.channel_names.clear();
      std::string chan;
      for (long long i = 0; i < *n && ls >> chan; ++i) h.channel_names.push_back(chan);
    }
  }
  return h;
}

Result<Bci2000Header> readBci2000Header(const std::filesystem::path& file) {
  auto data = readAll(file, static_cast<std::size_t>(kMaxBci2000HeaderBytes) + 4096);
  if (!data) return data.error();
  return parseBci2000Header(*data, file.string());
}

Result<std::vector<std::uint32_t>> bci2000State(std::string_view bytes, const Bci2000Header& h, const std::string& name) {
  const Bci2000Header::State* st = nullptr;
  for (const auto& s : h.states)
    if (s.name == name) st = &s;
  if (!st) return makeError(ErrorCode::kNotFound, "no state " + name);
  const int record_i = recordBytes(h);
  if (record_i <= 0 || h.header_len <= 0 || st->byte * 8 + st->bit + st->length > h.state_vector_len * 8 || st->length > 32)
    return makeError(ErrorCode::kBadInput, "state " + name + " lies outside the state vector");
  const auto record = static_cast<std::size_t>(record_i), header = static_cast<std::size_t>(h.header_len);
  const std::size_t n = bytes.size() > header ? (bytes.size() - header) / record : 0;
  std::vector<std::uint32_t> out(n);
  const int first = st->byte * 8 + st->bit;
  for (std::size_t i = 0; i < n; ++i) {
    const auto* sv = reinterpret_cast<const unsigned char*>(bytes.data() + header + (i + 1) * record -
                                                             static_cast<std::size_t>(h.state_vector_len));
    std::uint64_t bits = 0;  // little-endian bit order, from ByteLocation*8 + BitLocation
    for (int b = 0; b < st->length; ++b) {
      const int pos = first + b;
      if ((sv[pos / 8] >> (pos % 8)) & 1) bits |= 1ull << b;
    }
    out[i] = static_cast<std::uint32_t>(bits);
  }
  return out;
}

Result<std::vector<std::uint32_t>> readBci2000State(const std::filesystem::path& file, const Bci2000Header& h,
                                                    const std::string& name) {
  auto data = readAll(file);
  if (!data) return data.error();
  return bci2000State(*data, h, name);
}

namespace {

// libbiosig prints its warnings on stdout and stderr ("Warning GDF v1: SampleRate in Eventtable is
// not set ..."); sabci-cli's --json promises stdout holds only JSON, and a user should read sabci's
// messages, not a library's. While the library runs both go to a scratch file whose lines are
// then logged (info, module eeg, "libbiosig: ..."): the console's log shows them.
// What matters is handled and said by sabci (an unset event-table rate: the signal's rate is used).
// libbiosig is not thread-safe and the descriptors are the process's: one loading at a time (a
// dataset's subjects load side by side, study::DatasetEvaluation), the others wait here; what
// another thread writes meanwhile lands in the scratch file too and is logged.
class LibraryOutput {
 public:
  LibraryOutput() : lock_(mutex()) {
    std::fflush(stdout);
    std::fflush(stderr);
    scratch_ = std::tmpfile();
    if (!scratch_) return;
    saved_out_ = ::dup(STDOUT_FILENO);
    saved_err_ = ::dup(STDERR_FILENO);
    ::dup2(::fileno(scratch_), STDOUT_FILENO);
    ::dup2(::fileno(scratch_), STDERR_FILENO);
  }
  ~LibraryOutput() {
    if (!scratch_) return;
    std::fflush(stdout);
    std::fflush(stderr);
    ::dup2(saved_out_, STDOUT_FILENO);
    ::dup2(saved_err_, STDERR_FILENO);
    ::close(saved_out_);
    ::close(saved_err_);
    std::rewind(scratch_);
    char line[512];
    int lines = 0;
    while (std::fgets(line, sizeof line, scratch_) && lines++ < 50) {  // bounded: a library may babble
      std::string text(line);
      while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
      if (!text.empty()) log::info("eeg", "libbiosig: ", text);
    }
    std::fclose(scratch_);
  }
  LibraryOutput(const LibraryOutput&) = delete;
  LibraryOutput& operator=(const LibraryOutput&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;  // first: held from before the redirection until after the restore
  std::FILE* scratch_ = nullptr;
  int saved_out_ = -1, saved_err_ = -1;
};

std::string formatName(HDRTYPE* h) {
  switch (biosig_get_filetype(h)) {
    case EDF: return "EDF";
    case BDF: return "BDF";
    case GDF: return "GDF";
    case BCI2000: return "BCI2000";
    default: return GetFileTypeString(biosig_get_filetype(h));
  }
}

// The stimulus states of a BCI2000 file as events, from its bytes and checked header.
void addBci2000Events(Recording& r, std::string_view data, const Bci2000Header& h) {
  const auto code = bci2000State(data, h, "StimulusCode");
  if (!code) return;
  const auto type = bci2000State(data, h, "StimulusType");
  const double fs = r.info.sampling_rate_hz;
  for (std::size_t i = 0; i < code->size(); ++i) {
    if ((*code)[i] == 0 || (i > 0 && (*code)[i - 1] == (*code)[i])) continue;  // an onset: 0 -> k (or k -> k')
    std::size_t end = i;
    while (end < code->size() && (*code)[end] == (*code)[i]) ++end;
    const double dur = static_cast<double>(end - i) / fs;
    const auto s = static_cast<std::int64_t>(i);
    r.events.push_back({s / fs, dur, "StimulusCode=" + std::to_string((*code)[i]), s});
    if (type) r.events.push_back({s / fs, dur, "StimulusType=" + std::to_string((*type)[i]), s});
  }
  if (!h.channel_names.empty() && h.channel_names.size() == r.info.labels.size()) {
    r.raw_labels = h.channel_names;
    for (std::size_t c = 0; c < r.info.labels.size(); ++c) r.info.labels[c] = montage::normalise(h.channel_names[c]);
  }
}

}  // namespace

Result<Recording> loadRecording(const std::filesystem::path& file) {
  // XDF (LabRecorder's, or sabci's own in sourcedata/): our reader, one stream as the EEG
  if (const auto [xdf, stream] = splitXdfReference(file.string()); isXdf(xdf)) {
    auto x = readXdf(xdf);
    if (!x) return x.error();
    return recordingFromXdf(*x, stream);
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return makeError(ErrorCode::kIo, file.string() + ": no such file");
  // A BCI2000 file's header is checked by our own parser before libbiosig sees it: a bad one is
  // refused with the line and field at fault. The file is read once for both the check and the
  // stimulus states.
  std::string bci2000_bytes;
  std::optional<Bci2000Header> bci2000;
  if (auto head = readAll(file, 64); head && head->find("HeaderLen=") != std::string::npos) {
    auto bytes = readAll(file);
    if (!bytes) return bytes.error();
    auto h = parseBci2000Header(*bytes, file.string());
    if (!h) return h.error();
    bci2000_bytes = std::move(*bytes);
    bci2000 = std::move(*h);
  }
  LibraryOutput quiet;
  HDRTYPE* h = sopen(file.c_str(), "r", nullptr);
  if (h == nullptr || serror2(h)) {
    const char* err = h ? biosig_get_errormsg(h) : nullptr;
    const std::string msg = err ? err : "format not recognised";
    if (h) destructHDR(h);
    return makeError(ErrorCode::kBadInput, file.string() + ": not a readable EEG file (" + msg + ")");
  }
  Recording r;
  r.file = file;
  r.format = formatName(h);
  r.info.name = file.filename().string();
  r.info.sampling_rate_hz = biosig_get_samplerate(h);
  const long ns = biosig_get_number_of_channels(h);
  std::vector<int> channels;
  for (int c = 0; c < ns; ++c) {
    CHANNEL_TYPE* ch = biosig_get_channel(h, c);
    if (!ch->OnOff) continue;
    channels.push_back(c);
    r.raw_labels.push_back(biosig_channel_get_label(ch));
    r.info.labels.push_back(montage::normalise(r.raw_labels.back()));
  }
  const std::size_t got = sread(nullptr, 0, biosig_get_number_of_records(h), h);
  biosig_data_type* d = nullptr;
  size_t rows = 0, cols = 0;
  if (got == 0 || biosig_get_datablock(h, &d, &rows, &cols) != 0 || d == nullptr) {
    sclose(h);
    destructHDR(h);
    return makeError(ErrorCode::kBadInput, file.string() + ": no samples could be read");
  }
  r.samples = static_cast<std::int64_t>(rows);
  const std::size_t nc = r.info.labels.size();
  r.data.resize(rows * nc);
  for (std::size_t s = 0; s < rows; ++s)
    for (std::size_t c = 0; c < nc; ++c) r.data[s * nc + c] = static_cast<float>(d[c * rows + s]);
  // Events (EDF+ annotations, the GDF table).
  const double efs = biosig_get_eventtable_samplerate(h) > 0 ? biosig_get_eventtable_samplerate(h) : r.info.sampling_rate_hz;
  const size_t nev = biosig_get_number_of_events(h);
  for (size_t n = 0; n < nev; ++n) {
    uint16_t typ = 0, chn = 0;
    uint32_t pos = 0, dur = 0;
    gdf_time ts = 0;
    const char* desc = nullptr;
    if (biosig_get_nth_event(h, n, &typ, &pos, &chn, &dur, &ts, &desc) != 0) continue;
    EegEvent e;
    e.onset_s = pos / efs;
    e.duration_s = dur / efs;
    e.sample = static_cast<std::int64_t>(std::llround(e.onset_s * r.info.sampling_rate_hz));
    e.label = (desc && *desc) ? std::string(desc) : std::to_string(typ);
    r.events.push_back(e);
  }
  sclose(h);
  destructHDR(h);
  if (r.format == "BCI2000" && bci2000) addBci2000Events(r, bci2000_bytes, *bci2000);
  if (r.events.empty()) {
    const auto tsv = bidsEventsFile(file);
    if (!tsv.empty() && std::filesystem::exists(tsv, ec)) {
      auto ev = readBidsEvents(tsv, r.info.sampling_rate_hz);
      if (!ev) return ev.error();
      r.events = std::move(*ev);
    }
  }
  return r;
}

namespace {
// The value of BIDS entity `key` ("task", "run") in a file name, or empty.
std::string entity(const std::string& name, const std::string& key) {
  const std::string tag = key + "-";
  for (std::size_t at = 0; (at = name.find(tag, at)) != std::string::npos; at += tag.size()) {
    if (at != 0 && name[at - 1] != '_') continue;
    const std::size_t from = at + tag.size(), to = name.find('_', from);
    return name.substr(from, to == std::string::npos ? std::string::npos : to - from);
  }
  return {};
}
bool label(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isalnum(c); });
}
}  // namespace

std::string runLabel(const std::filesystem::path& file) {
  const std::string name = file.filename().string(), task = entity(name, "task"), run = entity(name, "run");
  if (task.empty()) return name;
  return run.empty() ? task : task + "_run-" + run;
}

bool RunSelection::takes(const std::filesystem::path& file) const {
  if (all()) return true;
  const std::string name = file.filename().string(), task = entity(name, "task"), run = entity(name, "run");
  for (const auto& r : runs) {
    const std::size_t cut = r.find("_run-");
    if (cut == std::string::npos ? r == task : (r.substr(0, cut) == task && r.substr(cut + 5) == run)) return true;
  }
  return false;
}

std::string RunSelection::text() const {
  if (all()) return "all";
  std::string t;
  for (const auto& r : runs) t += (t.empty() ? "" : ", ") + r;
  return t;
}

Result<RunSelection> parseRunSelection(const std::string& text) {
  RunSelection s;
  if (text == "all") return s;
  std::size_t from = 0;
  while (from <= text.size()) {
    const std::size_t to = std::min(text.find(',', from), text.size());
    std::string r = text.substr(from, to - from);
    if (r.rfind("task-", 0) == 0) r = r.substr(5);
    const std::size_t cut = r.find("_run-");
    const bool ok = cut == std::string::npos ? label(r) : label(r.substr(0, cut)) && label(r.substr(cut + 5));
    if (!ok)
      return makeError(ErrorCode::kBadInput, "'" + r + "' is not a task (training) or a task and run (goalcued_run-1)");
    s.runs.push_back(r);
    from = to + 1;
  }
  return s;
}

Result<std::vector<std::filesystem::path>> expandInputs(const std::vector<std::string>& inputs,
                                                        const RunSelection& select) {
  std::vector<std::filesystem::path> out;
  for (const auto& in : inputs) {
    if (!std::filesystem::is_directory(in)) {
      out.emplace_back(in);
      continue;
    }
    std::vector<std::filesystem::path> found;
    bool any = false;
    for (const auto& e : std::filesystem::recursive_directory_iterator(in)) {
      const std::string name = e.path().filename().string();
      if (!e.is_regular_file() || !(name.ends_with("_eeg.bdf") || name.ends_with("_eeg.edf"))) continue;
      any = true;
      if (select.takes(e.path())) found.push_back(e.path());
    }
    if (!any) return makeError(ErrorCode::kBadInput, in + ": a folder with no *_eeg.bdf or *_eeg.edf recording");
    if (found.empty())
      return makeError(ErrorCode::kBadInput, in + ": no recording of the runs " + select.text() +
                                                 " (--runs all, or --runs TASK[_run-N],... for others)");
    std::sort(found.begin(), found.end());
    out.insert(out.end(), found.begin(), found.end());
  }
  return out;
}

}  // namespace sabci::eeg
