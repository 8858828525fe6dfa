#pragma once
// An LSL stream's header (liblsl src/stream_info_impl.cpp): the <info> XML that a shortinfo
// reply carries, its fields, and the queries resolvers send ("name='X'", "type='EEG' and
// source_id='Y'", "session_id='default' and (name='X')"): conjunctions of field='value'
// comparisons, the subset of XPath that liblsl's resolve_byprop and resolve_streams produce.
#include <string>
#include <vector>

#include "sabci/common/result.hpp"
#include "sabci/lsl/sample_codec.hpp"

namespace sabci::lsl {

struct StreamInfo {
  std::string name, type;
  int channel_count = 0;
  ChannelFormat format = ChannelFormat::kFloat32;
  std::string source_id;
  double nominal_srate = 0;  // 0: irregular
  int version = 110;         // protocol version x 100
  double created_at = 0;
  std::string uid, session_id = "default", hostname;
  std::string v4address;
  int v4data_port = 0, v4service_port = 0;
  std::string v6address;
  int v6data_port = 0, v6service_port = 0;
  std::vector<std::string> channel_labels;  // <desc><channels><channel><label> (full info only)
  std::vector<std::string> channel_units;   // <desc><channels><channel><unit>, one per label
  std::string from_address;                 // where a resolver heard it (not part of the XML)
};

// The XML as pugixml writes liblsl's header (tab-indented, <desc /> empty unless labels are given).
std::string toXml(const StreamInfo& info, bool with_desc = false);
// Parses a shortinfo/fullinfo message; kProtocol for anything that is not a valid header. A
// header read from a file (an XDF stream header) need not carry the <uid> a peer must send.
enum class HeaderSource { kPeer, kFile };
Result<StreamInfo> parseXml(const std::string& xml, HeaderSource from = HeaderSource::kPeer);
// The text of the first <name> element in `xml` at or after `from` (entities resolved, bounded
// like every header field); false if there is none. The XML subset LSL and XDF headers use.
bool xmlChild(const std::string& xml, const std::string& name, std::string& out, std::size_t from = 0);
// Whether the stream matches a resolver's query (empty matches everything). Unsupported
// syntax matches nothing.
bool matchesQuery(const StreamInfo& info, const std::string& query);

}  // namespace sabci::lsl
