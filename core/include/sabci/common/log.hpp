#pragma once
// Logging: levelled messages to any number of sinks (stderr, a session log file, the GUI log view).
// Thread-safe; a sink is called with the lock held, so it must not log itself.
#include <chrono>
#include <functional>
#include <sstream>
#include <string>
#include <string_view>

namespace sabci::log {

enum class Level { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3 };

struct Record {
  Level level;
  std::chrono::system_clock::time_point time;
  std::string module;  // e.g. "robot", "vision"
  std::string message;
};

using Sink = std::function<void(const Record&)>;
using SinkId = int;

SinkId addSink(Sink sink);
void removeSink(SinkId id);
void setStderrLevel(Level level);  // the built-in stderr sink; kError+1 silences it
Level stderrLevel();

void write(Level level, std::string_view module, std::string message);
const char* levelName(Level level);
std::string format(const Record& record);  // "12:00:01.234 WARN  robot: ..."

// log::info("robot", "moved to ", x, " mm")
template <class... Args>
std::string concat(const Args&... args) {
  std::ostringstream os;
  (os << ... << args);
  return os.str();
}
template <class... Args>
void debug(std::string_view module, const Args&... args) { write(Level::kDebug, module, concat(args...)); }
template <class... Args>
void info(std::string_view module, const Args&... args) { write(Level::kInfo, module, concat(args...)); }
template <class... Args>
void warn(std::string_view module, const Args&... args) { write(Level::kWarn, module, concat(args...)); }
template <class... Args>
void error(std::string_view module, const Args&... args) { write(Level::kError, module, concat(args...)); }

}  // namespace sabci::log
