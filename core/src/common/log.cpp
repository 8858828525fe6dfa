#include "sabci/common/log.hpp"

#include <cstdio>
#include <ctime>
#include <map>
#include <mutex>

namespace sabci::log {
namespace {

struct Registry {
  std::mutex mutex;
  std::map<SinkId, Sink> sinks;
  SinkId next = 1;
  Level stderr_level = Level::kInfo;
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

SinkId addSink(Sink sink) {
  auto& r = registry();
  std::lock_guard lock(r.mutex);
  const SinkId id = r.next++;
  r.sinks.emplace(id, std::move(sink));
  return id;
}

void removeSink(SinkId id) {
  auto& r = registry();
  std::lock_guard lock(r.mutex);
  r.sinks.erase(id);
}

void setStderrLevel(Level level) {
  auto& r = registry();
  std::lock_guard lock(r.mutex);
  r.stderr_level = level;
}

Level stderrLevel() {
  auto& r = registry();
  std::lock_guard lock(r.mutex);
  return r.stderr_level;
}

const char* levelName(Level level) {
  switch (level) {
    case Level::kDebug: return "DEBUG";
    case Level::kInfo: return "INFO";
    case Level::kWarn: return "WARN";
    case Level::kError: return "ERROR";
  }
  return "?";
}

std::string format(const Record& record) {
  const auto t = std::chrono::system_clock::to_time_t(record.time);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(record.time.time_since_epoch()).count() % 1000;
  std::tm tm{};
  localtime_r(&t, &tm);
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "%02d:%02d:%02d.%03d", tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  char level[8];
  std::snprintf(level, sizeof level, "%-5s", levelName(record.level));
  return std::string(stamp) + " " + level + " " + record.module + ": " + record.message;
}

void write(Level level, std::string_view module, std::string message) {
  Record rec{level, std::chrono::system_clock::now(), std::string(module), std::move(message)};
  auto& r = registry();
  std::lock_guard lock(r.mutex);
  if (static_cast<int>(level) >= static_cast<int>(r.stderr_level)) {
    std::fprintf(stderr, "%s\n", format(rec).c_str());
  }
  for (auto& [id, sink] : r.sinks) sink(rec);
}

}  // namespace sabci::log
