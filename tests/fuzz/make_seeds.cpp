// Writes the seed corpora of the fuzz harnesses from sabci's own encoders and files, so that
// each harness starts from valid inputs and mutates towards the edges:
//   fuzz_make_seeds OUT_DIR     (OUT_DIR/<harness>/<seed>)
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "sabci/lsl/portable_archive.hpp"
#include "sabci/lsl/sample_codec.hpp"
#include "sabci/lsl/stream_info.hpp"
#include "sabci/robot/protocol1.hpp"
#include "sabci/session/bdf_writer.hpp"
#include "sabci/session/xdf_writer.hpp"

namespace fs = std::filesystem;
using namespace sabci;

namespace {
fs::path out_dir;
void put(const std::string& harness, const std::string& name, const std::string& bytes) {
  fs::create_directories(out_dir / harness);
  std::ofstream(out_dir / harness / name, std::ios::binary) << bytes;
}
void put(const std::string& harness, const std::string& name, const std::vector<std::uint8_t>& bytes) {
  put(harness, name, std::string(bytes.begin(), bytes.end()));
}
std::string slurp(const fs::path& p, std::size_t max = SIZE_MAX) {
  std::ifstream in(p, std::ios::binary);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return s.substr(0, max);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds OUT_DIR\n");
    return 2;
  }
  out_dir = argv[1];
  // LSL samples: selector bytes (format-1, channels-1) as the harness reads them, then samples
  for (int f = 1; f <= 7; ++f) {
    const auto format = static_cast<lsl::ChannelFormat>(f);
    std::vector<std::uint8_t> b{static_cast<std::uint8_t>(f - 1), 3};
    for (int offset : {4, 2}) lsl::encodeSample(format, 4, lsl::testPattern(format, 4, offset), b);
    lsl::Sample s;
    s.timestamp = 12345.678;
    s.values = {1, -2, 3.5, 1e6};
    s.strings = {"LHIM", "", std::string(300, 'x'), "stimulus:REST"};
    lsl::encodeSample(format, 4, s, b);
    put("lsl_sample", std::string("format") + std::to_string(f), b);
    // the 1.00 archive: header, shortinfo, test patterns, a sample
    std::vector<std::uint8_t> a{static_cast<std::uint8_t>(f - 1)};
    lsl::archive::header(a);
    lsl::archive::string(a, "<?xml version=\"1.0\"?><info><name>x</name></info>");
    lsl::archive::sample(a, format, 4, lsl::testPattern(format, 4, 4), true);
    lsl::archive::sample(a, format, 4, s, false);
    put("lsl_archive", std::string("format") + std::to_string(f), a);
  }
  // stream headers
  lsl::StreamInfo i;
  i.name = "sabci-eeg";
  i.type = "EEG";
  i.channel_count = 3;
  i.nominal_srate = 1000;
  i.source_id = "sabci-eeg";
  i.uid = "3f0c1e9a-0000-4000-8000-000000000001";
  i.hostname = "lab-pc";
  i.v4address = "127.0.0.1";
  i.v4data_port = 16573;
  i.v4service_port = 16572;
  i.channel_labels = {"C3", "Cz", "C4 & <ref>"};
  put("lsl_info", "shortinfo", lsl::toXml(i, false));
  put("lsl_info", "fullinfo", lsl::toXml(i, true));
  put("lsl_info", "entities", "<info><name>&#67;&#x33;&amp;&lt;</name><channel_count>1</channel_count>"
                              "<channel_format>string</channel_format><uid>u</uid></info>");
  for (const char* q : {"name='sabci-eeg'", "session_id='default' and (name='sabci-eeg')",
                        "type='EEG' and source_id='sabci-eeg' and channel_count='3'", ""})
    put("lsl_query", "q" + std::to_string(std::string(q).size()), q);
  put("lsl_handshake", "request110",
      "LSL:streamfeed/110 3f0c1e9a\r\nNative-Byte-Order: 1234\r\nEndian-Performance: 0\r\nHas-IEEE754-Floats: 1\r\n"
      "Supports-Subnormals: 1\r\nValue-Size: 4\r\nData-Protocol-Version: 110\r\nMax-Buffer-Length: 360\r\n"
      "Max-Chunk-Length: 0\r\nHostname: lab\r\nSource-Id: x\r\nSession-Id: default");
  put("lsl_handshake", "request100", "LSL:streamfeed\r\n360 0");
  put("lsl_handshake", "reply", "LSL/110 200 OK\r\nUID: 3f0c1e9a\r\nByte-Order: 1234\r\nSuppress-Subnormals: 0\r\n"
                                "Data-Protocol-Version: 110");
  put("lsl_handshake", "refusal", "LSL/110 404 Not found");
  put("lsl_config", "machine", "[ports]\nMulticastPort = 26571\nBasePort = 26572\nPortRange = 16\n"
                               "[multicast]\nResolveScope = machine\nListenAddress = 127.0.0.1\n");
  put("lsl_config", "site", "[multicast]\nResolveScope = site\nLinkAddresses = {255.255.255.255, 224.0.0.183, FF02:113D:6FDD:2C17:A643:FFE2:1BD1:3CD2}\n"
                            "TTLOverride = 1\n[lab]\nKnownPeers = {10.0.0.2, lab-pc}\nSessionID = study7\n");
  // servo bus bytes: replies, an echo, noise
  namespace p1 = robot::protocol1;
  std::vector<std::uint8_t> bus;
  const std::uint8_t pos[2] = {0x00, 0x02};
  for (const auto& p : {p1::ping(1), p1::status(1, 0), p1::read(3, 36, 2), p1::status(3, 0, pos), p1::status(4, 0x20),
                        p1::Bytes{0xFF, 0x00, 0xFF, 0xFF, 0x02}, p1::status(5, 0x04, pos)})
    bus.insert(bus.end(), p.begin(), p.end());
  put("dynamixel_status", "replies", bus);
  // a BDF as a writer leaves it after a crash (header, two records and a half)
  const fs::path bdf = fs::temp_directory_path() / "sabci_seed.bdf";
  {
    session::BdfHeaderInfo info;
    info.start.tm_year = 126;
    info.start.tm_mday = 16;
    auto w = session::BdfWriter::create(bdf, {{"EEG C3"}, {"EEG C4"}}, 64, info);
    std::vector<float> x(2 * 160, 3.0f);
    (void)(*w)->write(x.data(), 160);
    (*w)->annotate(0.5, 1, "LHIM");
    (void)(*w)->write(x.data(), 10);
    put("bdf_repair", "crashed", slurp(bdf));  // before close: records -1, a partial one in memory
    (void)(*w)->close();
    put("bdf_repair", "closed", slurp(bdf));
  }
  fs::remove(bdf);
  // an XDF as sabci records a run (EEG, markers, an offset of another clock), killed and closed
  const fs::path xdf = fs::temp_directory_path() / "sabci_seed.xdf";
  {
    auto w = session::XdfWriter::create(xdf, {2.0, 1.0});
    auto eeg = (*w)->addStream({"sabci-eeg", "EEG", 2, 64, session::XdfFormat::kFloat32, {"C3", "C4"}, "microvolts", "sim"});
    auto mk = (*w)->addStream({"sabci-markers", "Markers", 1, 0, session::XdfFormat::kString, {}, "", "m"});
    auto ext = (*w)->addStream({"ext", "Mocap", 1, 0, session::XdfFormat::kDouble64, {}, "", "x"});
    std::vector<double> v(2 * 16, 1.5);
    for (int k = 0; k < 12; ++k) {
      (void)(*w)->writeNumeric(*eeg, v, k * 0.25);
      if (k % 4 == 0) {
        const std::string s[] = {k ? "stimulus:LHIM" : "baseline"};
        (void)(*w)->writeStrings(*mk, s, k * 0.25 + 0.01);
        const double one[] = {k * 1.0}, stamp[] = {k * 0.25 + 7};
        (void)(*w)->writeNumeric(*ext, one, 0, stamp);
        (void)(*w)->clockOffset(*ext, k * 0.25 + 7, -7.0);
      }
    }
    put("xdf", "killed", slurp(xdf));
    (void)(*w)->close();
    put("xdf", "closed", slurp(xdf));
  }
  fs::remove(xdf);
  // BCI2000: the header and the first records of the shared P300 recording
  for (const auto& e : fs::recursive_directory_iterator(SABCI_SHARED_EEG))
    if (e.path().extension() == ".dat") {
      const std::string all = slurp(e.path(), 1 << 20);
      const auto len = std::stoul(all.substr(all.find("HeaderLen=") + 10, 12));
      put("bci2000", e.path().stem().string(), all.substr(0, std::min<std::size_t>(all.size(), len + 60 * 10)));
    }
  return 0;
}
