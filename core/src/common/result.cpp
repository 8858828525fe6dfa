#include "sabci/common/result.hpp"

namespace sabci {

const char* toString(ErrorCode code) {
  switch (code) {
    case ErrorCode::kIo: return "I/O error";
    case ErrorCode::kTimeout: return "timeout";
    case ErrorCode::kProtocol: return "protocol error";
    case ErrorCode::kDevice: return "device fault";
    case ErrorCode::kUnreachable: return "unreachable";
    case ErrorCode::kRefused: return "refused";
    case ErrorCode::kNotFound: return "not found";
    case ErrorCode::kBadInput: return "bad input";
    case ErrorCode::kAborted: return "aborted";
  }
  return "error";
}

}  // namespace sabci
