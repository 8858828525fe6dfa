#pragma once
// Bounds on everything an LSL peer states. A peer is any host that can reach our sockets, so a
// header, a handshake or a sample that exceeds one of these is refused (and counted) before any
// memory is sized from it. liblsl itself has no such limits; these are far above real streams
// (the largest EEG amplifiers have 512 channels; markers are short strings).
#include <chrono>
#include <cstddef>

namespace sabci::lsl::limits {

constexpr int kMaxChannels = 4096;                        // <channel_count>
constexpr std::size_t kMaxHeaderBytes = 1 << 20;          // an <info> document (shortinfo or fullinfo)
constexpr std::size_t kMaxHandshakeBytes = 64 * 1024;     // request line + headers of a feed
constexpr std::size_t kMaxStringBytes = 1 << 20;          // one string value of a string sample
constexpr std::size_t kMaxSampleBytes = 16 << 20;         // bytes waiting for one whole sample
constexpr std::size_t kMaxFieldBytes = 1024;              // name, type, source_id, hostname, ...
constexpr double kMaxRateHz = 1e6;                        // <nominal_srate>
constexpr int kMaxConsumers = 16;                         // TCP sessions served at once per outlet
constexpr std::chrono::milliseconds kSendTimeout{2000};   // a consumer that takes no bytes this long is dropped

}  // namespace sabci::lsl::limits
