#pragma once
// Numbers read from outside (network headers, device files, config text) without exceptions:
// the whole text must be the number (surrounding blanks allowed), and it must lie in [lo, hi].
// std::stoi/stod throw, accept trailing junk and overflow silently into UB casts; these do not.
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace sabci::parse {

inline std::string_view trimmed(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

// A decimal (or, with base 16, hexadecimal) integer in [lo, hi].
inline std::optional<long long> integer(std::string_view text, long long lo = std::numeric_limits<long long>::min(),
                                        long long hi = std::numeric_limits<long long>::max(), int base = 10) {
  std::string_view s = trimmed(text);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  long long v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v, base);
  if (ec != std::errc() || end != s.data() + s.size() || v < lo || v > hi) return std::nullopt;
  return v;
}

// A finite real number in [lo, hi] (no NaN, no infinity, no trailing text).
inline std::optional<double> real(std::string_view text, double lo = -std::numeric_limits<double>::max(),
                                  double hi = std::numeric_limits<double>::max()) {
  const std::string s(trimmed(text));
  if (s.empty() || s.size() > 64) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);  // locale "C" in sabci's programs
  if (end != s.c_str() + s.size() || !std::isfinite(v) || v < lo || v > hi) return std::nullopt;
  return v;
}

}  // namespace sabci::parse
