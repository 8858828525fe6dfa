#pragma once
// Result<T> / Status: the value-or-error type of device and control paths.
// Exceptions are kept for load/config boundaries (see common/load_error.hpp).
#include <string>
#include <utility>
#include <variant>

namespace sabci {

enum class ErrorCode {
  kIo,           // device or file I/O failed
  kTimeout,      // a device did not answer in time
  kProtocol,     // malformed or unexpected bytes/packets
  kDevice,       // the device reported a fault (e.g. servo overload)
  kUnreachable,  // geometric target outside the workspace
  kRefused,      // request refused for safety (limits, e-stop)
  kNotFound,     // a thing asked for is not there (marker, stream, file)
  kBadInput,     // bad user input or file
  kAborted,      // stopped by the user
};

const char* toString(ErrorCode code);

struct Error {
  ErrorCode code;
  std::string message;
};

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Result(Error error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  const T& value() const& { return std::get<0>(v_); }
  T& value() & { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }
  const Error& error() const { return std::get<1>(v_); }
  T valueOr(T fallback) const { return ok() ? value() : std::move(fallback); }

 private:
  std::variant<T, Error> v_;
};

template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error error) : error_(std::move(error)), ok_(false) {}  // NOLINT(google-explicit-constructor)
  bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const Error& error() const { return error_; }

 private:
  Error error_{ErrorCode::kIo, {}};
  bool ok_ = true;
};

using Status = Result<void>;

inline Error makeError(ErrorCode code, std::string message) { return Error{code, std::move(message)}; }

}  // namespace sabci
