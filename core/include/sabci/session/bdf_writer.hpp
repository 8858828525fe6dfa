#pragma once
// A streaming BDF+ writer (24-bit samples; the EDF+ specification of Kemp & Olivan 2003 with
// BioSemi's 24-bit BDF), built for crash safety: the header is written first with the number of
// data records as -1 ("unknown", which EDF+ allows while recording), each data record is written
// and flushed as soon as its samples are complete, and annotations travel as TALs in the
// "BDF Annotations" signal of the next record written. After a crash, repairBdf() counts the
// whole records on disk, cuts a partial one and writes the count into the header. Records are
// fsynced every few seconds (sync_every_records) and at close, so a power cut, not only a
// crash of the program, loses at most those seconds.
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <deque>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sabci/common/result.hpp"

namespace sabci::session {

struct BdfChannel {
  std::string label;  // e.g. "EEG Fp1" (EDF+ "type label")
  std::string unit = "uV";
  double physical_min = -262144, physical_max = 262144;  // µV: 1/32 µV steps over 24 bits
  std::string transducer, prefiltering;
};

// fsync after every this many records by default: a power cut loses at most these seconds
constexpr int kSyncEveryRecords = 5;

struct BdfHeaderInfo {
  std::string patient = "X X X X";           // EDF+: code sex birthdate name
  std::string recording_tail = "X X sabci";  // after "Startdate dd-MMM-yyyy "
  std::tm start{};                           // local start date and time
  double record_s = 1.0;
  int annotation_samples = 256;  // per record (3 bytes each)
  int sync_every_records = kSyncEveryRecords;  // fsync after every this many records (0: only at close)
};

class BdfWriter {
 public:
  static Result<std::unique_ptr<BdfWriter>> create(const std::filesystem::path& file, std::vector<BdfChannel> channels,
                                                   double rate_hz, BdfHeaderInfo info);
  ~BdfWriter();
  BdfWriter(const BdfWriter&) = delete;
  BdfWriter& operator=(const BdfWriter&) = delete;

  // Sample-major samples of every channel (µV); whole records are written and flushed at once.
  Status write(const float* data, std::size_t samples);
  // An annotation (onset in seconds from the file's start); written with the next record. A
  // text too long for one record's annotation signal is split into TALs of the same onset.
  void annotate(double onset_s, double duration_s, const std::string& text);
  // Writes the last partial record padded with zeros (annotated "recording ends" where the real
  // samples end), records for annotations still waiting, the record count; fsyncs and closes.
  Status close();
  // Forgets samples beyond the first `total` ones that are still in memory (the session's end
  // falls inside the partial record: samples taken after it are not the session's).
  void keepAtMost(std::int64_t total);

  std::int64_t records() const { return records_; }
  double durationS() const;  // of the samples written (the padding of the last record left out)
  std::int64_t nonFiniteSamples() const { return nonfinite_; }  // NaN/inf written as the range's ends
  std::size_t paddedSamples() const { return padded_; }
  std::size_t pendingAnnotations() const { return annotations_.size(); }
  std::size_t recordSamples() const { return per_record_; }

 private:
  BdfWriter() = default;
  Status writeRecord();
  std::filesystem::path file_;
  std::FILE* f_ = nullptr;
  std::vector<BdfChannel> channels_;
  BdfHeaderInfo info_;
  std::size_t per_record_ = 0;  // samples per channel per record
  std::vector<float> buffer_;   // the record being filled, sample-major
  std::size_t filled_ = 0;
  std::int64_t records_ = 0, samples_ = 0, nonfinite_ = 0;
  std::size_t padded_ = 0;
  std::deque<std::string> annotations_;  // encoded TALs waiting for a record
  std::vector<unsigned char> record_;
  std::vector<double> gain_, offset_;
};

// The EDF+ TAL of one annotation: "+onset\x15duration\x14text\x14\0" (duration left out if 0).
std::string encodeTal(double onset_s, double duration_s, const std::string& text);

struct BdfRepair {
  std::int64_t header_records = 0;  // what the header said (-1 while recording)
  std::int64_t records = 0;         // whole records on disk
  std::int64_t bytes_cut = 0;       // a partial record at the end
  bool changed = false;
};
// Fixes a BDF/EDF whose writer died: number of records from the file size, partial record cut.
Result<BdfRepair> repairBdf(const std::filesystem::path& file);

}  // namespace sabci::session
