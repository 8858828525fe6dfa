// Issue 20, "done when": an XDF made by a writer other than sabci's (built here chunk by chunk
// from the specification, the way LabRecorder lays it out: an EEG stream stamped per sample, a
// marker stream on another clock with its offsets, an unrelated stream) trains with the same
// cross-validated accuracy as the EDF+ it was made from; `xdf info --json` describes it.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_test_util.hpp"
#include "sabci/eeg/recording.hpp"
#include "support/xdf_spec.hpp"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kEdf = std::string(SABCI_SHARED_EEG) + "/eegmmidb/";

// The EDF+ recording as LabRecorder would have written it from an LSL amplifier and an LSL
// marker source whose clock runs 1000 s ahead (its offsets say so every 5 s).
sabci::eeg::Recording toXdf(const fs::path& edf, const fs::path& out) {
  auto rec = sabci::eeg::loadRecording(edf);
  EXPECT_TRUE(rec.ok()) << rec.error().message;
  const auto& r = *rec;
  const double fs = r.info.sampling_rate_hz, t0 = 73421.5;
  sabci::test::XdfSpec x;
  x.fileHeader().streamHeader(1, "BioSemi", "EEG", static_cast<int>(r.info.channelCount()), fs, "float32", r.raw_labels,
                              "microvolts");
  x.streamHeader(2, "Cues", "Markers", 1, 0, "string");
  x.streamHeader(3, "Accelerometer", "Mocap", 3, 50, "float32");
  const std::size_t nc = r.info.channelCount();
  std::size_t next_event = 0;
  for (std::int64_t at = 0; at < r.samples; at += 32) {
    const std::int64_t n = std::min<std::int64_t>(32, r.samples - at);
    std::vector<std::vector<float>> rows(static_cast<std::size_t>(n));
    std::vector<double> stamps;
    for (std::int64_t i = 0; i < n; ++i) {
      rows[static_cast<std::size_t>(i)].assign(r.data.begin() + static_cast<std::ptrdiff_t>((at + i) * nc),
                                               r.data.begin() + static_cast<std::ptrdiff_t>((at + i + 1) * nc));
      stamps.push_back(t0 + static_cast<double>(at + i) / fs);
    }
    x.samples<float>(1, rows, stamps);
    const double until = static_cast<double>(at + n) / fs;
    for (; next_event < r.events.size() && r.events[next_event].onset_s < until; ++next_event)
      x.strings(2, {r.events[next_event].label}, {t0 + 1000 + r.events[next_event].onset_s});
    if (at % static_cast<std::int64_t>(5 * fs) < 32) {
      x.clockOffset(2, t0 + 1000 + static_cast<double>(at) / fs, -1000.0);
      x.samples<float>(3, {{0, 0, 9.81f}}, {t0 + static_cast<double>(at) / fs});
    }
    if (at % static_cast<std::int64_t>(10 * fs) < 32) x.boundary();
  }
  x.save(out);
  return r;
}

}  // namespace

TEST(CliXdf, TrainOnAnXdfFromAnotherWriterGivesTheAccuracyOfTheEquivalentEdfPlus) {
  const fs::path dir = "/tmp/sabci_cli_xdf_" + std::to_string(::getpid());
  fs::create_directories(dir);
  std::string edfs, xdfs;
  for (const char* run : {"S001R04", "S001R08"}) {
    toXdf(kEdf + run + ".edf", dir / (std::string(run) + ".xdf"));
    edfs += " " + kEdf + run + ".edf";
    xdfs += " " + (dir / (std::string(run) + ".xdf")).string();
  }
  const std::string opts = " --pipeline paper --events T1=LHIM,T2=RHIM --cv 5 --repeats 2 --seed 0 --json";
  const CliRun a = runCli("train" + edfs + opts);
  const CliRun b = runCli("train" + xdfs + opts);
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const json ja = json::parse(a.out), jb = json::parse(b.out);
  EXPECT_EQ(jb["n_trials"], ja["n_trials"]);
  EXPECT_GE(ja["n_trials"].get<int>(), 28);
  EXPECT_DOUBLE_EQ(jb["cv_accuracy"].get<double>(), ja["cv_accuracy"].get<double>());
  EXPECT_EQ(jb["features"], ja["features"]);

  // the same through a named stream, and `eeg info` sees the same events
  const CliRun named = runCli("train " + (dir / "S001R04.xdf").string() + "#BioSemi " + (dir / "S001R08.xdf").string() +
                              "#EEG" + opts);
  ASSERT_EQ(named.status, 0) << named.err;
  EXPECT_DOUBLE_EQ(json::parse(named.out)["cv_accuracy"].get<double>(), ja["cv_accuracy"].get<double>());
  const json ea = json::parse(runCli("eeg info " + kEdf + "S001R04.edf --json").out);
  const json eb = json::parse(runCli("eeg info " + (dir / "S001R04.xdf").string() + " --json").out);
  EXPECT_EQ(eb["events"], ea["events"]);
  EXPECT_EQ(eb["channels"], ea["channels"]);
  EXPECT_EQ(eb["n_samples"], ea["n_samples"]);
  EXPECT_EQ(eb["format"], "XDF");
  fs::remove_all(dir);
}

TEST(CliXdf, InfoListsEveryStreamWithItsRateDurationAndClockOffsets) {
  const fs::path dir = "/tmp/sabci_cli_xdf_info_" + std::to_string(::getpid());
  fs::create_directories(dir);
  const auto rec = toXdf(kEdf + "S001R04.edf", dir / "r.xdf");
  const CliRun r = runCli("xdf info " + (dir / "r.xdf").string() + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["streams"].size(), 3u);
  const json& eeg = j["streams"][0];
  EXPECT_EQ(eeg["name"], "BioSemi");
  EXPECT_EQ(eeg["type"], "EEG");
  EXPECT_EQ(eeg["channel_count"], 64);
  EXPECT_EQ(eeg["nominal_srate"], 160.0);
  EXPECT_EQ(eeg["n_samples"], rec.samples);
  EXPECT_NEAR(eeg["duration_s"].get<double>(), static_cast<double>(rec.samples - 1) / 160.0, 1e-6);
  EXPECT_NEAR(eeg["measured_srate"].get<double>(), 160.0, 1e-6);
  EXPECT_EQ(eeg["clock_offsets"]["count"], 0);
  const json& cues = j["streams"][1];
  EXPECT_EQ(cues["channel_format"], "string");
  EXPECT_EQ(cues["n_samples"], rec.events.size());
  EXPECT_GE(cues["clock_offsets"]["count"].get<int>(), 24);  // every 5 s of 2 min
  EXPECT_DOUBLE_EQ(cues["clock_offsets"]["mean_s"].get<double>(), -1000.0);
  EXPECT_FALSE(j["cut"].get<bool>());
  EXPECT_GE(j["boundaries"].get<int>(), 12);

  // text output, and refusals: not XDF is a usage error naming the file; a missing file is runtime
  const CliRun text = runCli("xdf info " + (dir / "r.xdf").string());
  EXPECT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("BioSemi"), std::string::npos);
  const CliRun bad = runCli("xdf info " + kEdf + "S001R04.edf");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("S001R04.edf: byte 0"), std::string::npos) << bad.err;
  EXPECT_EQ(runCli("xdf info " + (dir / "none.xdf").string()).status, 2);  // a missing input: usage (CLI.md)
  EXPECT_EQ(runCli("xdf info").status, 2);
  fs::remove_all(dir);
}
