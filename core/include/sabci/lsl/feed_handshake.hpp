#pragma once
// The text of the LSL feed handshake (liblsl src/tcp_server.cpp, data_receiver.cpp), parsed
// without sockets so that every byte a peer can send is checked in one place (and fuzzed):
//   request  "LSL:streamfeed/110 UID\r\nKey: value\r\n...\r\n\r\n"  (or the 1.00 form
//            "LSL:streamfeed\r\nMAX_BUFFERED CHUNK\r\n")
//   reply    "LSL/110 200 OK\r\nUID: ...\r\nByte-Order: 1234\r\n...\r\n\r\n"
// Keys are case-insensitive; a value may carry "; comments"; an unparsable number keeps the
// default, as liblsl does. Everything is bounded by limits::kMaxHandshakeBytes.
#include <string>

#include "sabci/common/result.hpp"

namespace sabci::lsl {

struct FeedRequest {
  int version = 100;           // 100 for the old "LSL:streamfeed", else the number after '/'
  std::string uid;             // the stream the client wants (empty: any)
  int byte_order = 1234;       // Native-Byte-Order
  int value_size = -1;         // Value-Size (-1: not said)
  int client_version = 100;    // Protocol-Version (defaults to `version`)
  int max_buffered = -1;       // Max-Buffer-Length, or the 1.00 form's first number (-1: not said)
  bool subnormals = true;      // Supports-Subnormals
};
// `head`: the request line and everything up to (not including) the blank line; for the 1.00
// form, the request line and the parameter line.
Result<FeedRequest> parseFeedRequest(const std::string& head);

struct FeedReply {
  int status = 0;  // 200, 404, 505, ...
  std::string status_line;
  std::string uid;
  int byte_order = 1234;
  int version = 110;  // Data-Protocol-Version
  bool suppress_subnormals = false;
};
// `head`: the status line and headers up to (not including) the blank line. kProtocol for a
// status line that is not "LSL/1xx NNN ..." or a header value out of range.
Result<FeedReply> parseFeedReply(const std::string& head);

}  // namespace sabci::lsl
