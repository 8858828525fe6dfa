#include "sabci/lsl/feed_handshake.hpp"

#include <sstream>

#include "common/parse_number.hpp"
#include "sabci/lsl/limits.hpp"
#include "text.hpp"

namespace sabci::lsl {

using text::lower;
using text::trim;

namespace {

// Calls f(key, value) for each "Key: value" line after the first, keys lower-cased, values
// trimmed and cut at ';'.
template <class F>
void eachHeader(const std::string& head, F f) {
  std::istringstream in(head);
  std::string line;
  std::getline(in, line);  // the request or status line
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string value = trim(line.substr(colon + 1));
    if (const auto semi = value.find(';'); semi != std::string::npos) value = trim(value.substr(0, semi));
    f(lower(trim(line.substr(0, colon))), value);
  }
}

}  // namespace

Result<FeedRequest> parseFeedRequest(const std::string& head) {
  if (head.size() > limits::kMaxHandshakeBytes) return makeError(ErrorCode::kProtocol, "LSL feed request: too long");
  FeedRequest r;
  const std::string first = trim(head.substr(0, head.find('\n')));
  if (first == "LSL:streamfeed") {  // 1.00: "<max buffered> <chunk granularity>"
    std::istringstream params(head.find('\n') == std::string::npos ? std::string() : head.substr(head.find('\n') + 1));
    std::string n;
    params >> n;
    r.max_buffered = static_cast<int>(parse::integer(n, 0, INT32_MAX).value_or(-1));
    r.version = r.client_version = 100;
    return r;
  }
  if (first.rfind("LSL:streamfeed/", 0) != 0) return makeError(ErrorCode::kProtocol, "LSL feed request: not a streamfeed");
  std::istringstream line(first);
  std::string what;
  line >> what >> r.uid;
  const auto v = parse::integer(what.substr(what.find('/') + 1), 0, 100000);
  if (!v) return makeError(ErrorCode::kProtocol, "LSL feed request: bad version in '" + what.substr(0, 40) + "'");
  if (r.uid.size() > limits::kMaxFieldBytes) return makeError(ErrorCode::kProtocol, "LSL feed request: UID too long");
  r.version = r.client_version = static_cast<int>(*v);
  eachHeader(head, [&](const std::string& key, const std::string& value) {
    auto number = [&](int& target, long long lo, long long hi) {
      if (const auto n = parse::integer(value, lo, hi)) target = static_cast<int>(*n);
    };
    if (key == "native-byte-order")
      number(r.byte_order, 0, 9999);
    else if (key == "supports-subnormals")
      r.subnormals = value != "0" && lower(value) != "false";
    else if (key == "value-size")
      number(r.value_size, 0, 64);
    else if (key == "max-buffer-length")
      number(r.max_buffered, 0, INT32_MAX);
    else if (key == "protocol-version")
      number(r.client_version, 0, 100000);
  });
  return r;
}

Result<FeedReply> parseFeedReply(const std::string& head) {
  if (head.size() > limits::kMaxHandshakeBytes) return makeError(ErrorCode::kProtocol, "LSL feed reply: too long");
  FeedReply r;
  r.status_line = trim(head.substr(0, head.find('\n')));
  std::istringstream status(r.status_line);
  std::string proto, code;
  status >> proto >> code;
  const auto n = parse::integer(code, 100, 999);
  if (proto.rfind("LSL/", 0) != 0 || !n)
    return makeError(ErrorCode::kProtocol, "LSL feed reply: bad status line '" + r.status_line.substr(0, 60) + "'");
  r.status = static_cast<int>(*n);
  Status bad;
  eachHeader(head, [&](const std::string& key, const std::string& value) {
    auto number = [&](int& target, const char* what) {
      const auto x = parse::integer(value, 0, 100000);
      if (!x && bad) bad = makeError(ErrorCode::kProtocol, std::string("LSL feed reply: bad ") + what + " '" + value.substr(0, 32) + "'");
      if (x) target = static_cast<int>(*x);
    };
    if (key == "byte-order")
      number(r.byte_order, "Byte-Order");
    else if (key == "data-protocol-version")
      number(r.version, "Data-Protocol-Version");
    else if (key == "uid")
      r.uid = value.substr(0, limits::kMaxFieldBytes);
    else if (key == "suppress-subnormals")
      r.suppress_subnormals = value == "1" || lower(value) == "true";
  });
  if (!bad) return bad.error();
  if (r.byte_order != 1234 && r.byte_order != 4321)
    return makeError(ErrorCode::kProtocol, "LSL feed reply: Byte-Order " + std::to_string(r.byte_order));
  return r;
}

}  // namespace sabci::lsl
