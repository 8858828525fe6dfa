#pragma once
// Reading a model file's fields (a model file is outside input): every field is checked before
// anything is sized from it, and each problem names its field ("pairs[0].features[1].band_hz:
// ..."). The readers throw ModelError; decode/model.cpp turns it into a Result.
#include <Eigen/Core>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sabci/common/format.hpp"

namespace sabci::decode::fields {

struct ModelError {
  std::string message;
};
[[noreturn]] inline void fail(const std::string& field, const std::string& problem) {
  throw ModelError{field + ": " + problem};
}
inline std::string join(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}
inline const nlohmann::json& at(const nlohmann::json& j, const char* key, const std::string& parent) {
  if (!j.is_object() || !j.contains(key)) fail(join(parent, key), "missing");
  return j.at(key);
}
inline double finite(const nlohmann::json& j, const std::string& field, double lo, double hi) {
  if (!j.is_number()) fail(field, "expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v) || v < lo || v > hi)
    fail(field, "must be a finite number in [" + decimal(lo, 6) + ", " + decimal(hi, 6) + "]");
  return v;
}
inline int integer(const nlohmann::json& j, const std::string& field, int lo, int hi) {
  if (!j.is_number_integer()) fail(field, "expected a whole number");
  const auto v = j.get<std::int64_t>();
  if (v < lo || v > hi) fail(field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(v);
}
inline std::string text(const nlohmann::json& j, const std::string& field) {
  if (!j.is_string()) fail(field, "expected a string");
  return j.get<std::string>();
}
inline const nlohmann::json& array(const nlohmann::json& j, const std::string& field, std::size_t lo, std::size_t hi) {
  if (!j.is_array() || j.size() < lo || j.size() > hi)
    fail(field, "expected a list of " + std::to_string(lo) + ".." + std::to_string(hi) + " entries");
  return j;
}
inline std::string item(const std::string& field, std::size_t i) { return field + "[" + std::to_string(i) + "]"; }
// A vector of exactly n finite numbers.
inline Eigen::VectorXd vector(const nlohmann::json& j, const std::string& field, std::size_t n) {
  const auto& a = array(j, field, n, n);
  Eigen::VectorXd v(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) v(static_cast<Eigen::Index>(i)) = finite(a[i], field, -1e12, 1e12);
  return v;
}
// A rows x cols matrix (a list of rows); rows or cols < 0: any count up to max.
inline Eigen::MatrixXd matrix(const nlohmann::json& j, const std::string& field, long rows, long cols,
                              std::size_t max = 1024) {
  const auto& r = array(j, field, rows < 0 ? 1 : static_cast<std::size_t>(rows), rows < 0 ? max : static_cast<std::size_t>(rows));
  const std::size_t nc = cols < 0 ? (r[0].is_array() ? r[0].size() : 0) : static_cast<std::size_t>(cols);
  if (nc == 0 || nc > max) fail(item(field, 0), "expected a list of 1.." + std::to_string(max) + " entries");
  Eigen::MatrixXd m(static_cast<Eigen::Index>(r.size()), static_cast<Eigen::Index>(nc));
  for (std::size_t i = 0; i < r.size(); ++i)
    m.row(static_cast<Eigen::Index>(i)) = vector(r[i], item(field, i), nc).transpose();
  return m;
}

}  // namespace sabci::decode::fields
