#pragma once
// A YAML file being loaded: every error it raises names file:line: field: problem.
// Internal to core (yaml-cpp is not part of sabci's public headers).
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <typeinfo>

#include "sabci/common/load_error.hpp"

namespace sabci {

class YamlFile {
 public:
  static YamlFile load(const std::filesystem::path& path);  // throws LoadError
  static YamlFile parse(const std::string& text, const std::string& name);
  static std::string readText(const std::filesystem::path& path);  // throws LoadError

  const YAML::Node& root() const { return root_; }
  const std::string& name() const { return name_; }
  static int line(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& field, const std::string& problem) const {
    throw LoadError(name_, line(at), field, problem);
  }

  // The map entry `key` of `map`; a missing entry is an error at the map's line.
  YAML::Node require(const YAML::Node& map, const std::string& key, const std::string& field) const;

  template <class T>
  T as(const YAML::Node& node, const std::string& field) const {
    try {
      if (!node.IsScalar()) fail(node, field, std::string("expected ") + kindName<T>());
      return node.as<T>();
    } catch (const YAML::Exception&) {
      fail(node, field, std::string("expected ") + kindName<T>() + ", got '" + node.Scalar() + "'");
    }
  }
  template <class T>
  T get(const YAML::Node& map, const std::string& key, const std::string& field) const {
    return as<T>(require(map, key, field), field);
  }
  template <class T>
  T get(const YAML::Node& map, const std::string& key, const std::string& field, T fallback) const {
    const YAML::Node n = map[key];
    return n ? as<T>(n, field) : fallback;
  }
  void requireMap(const YAML::Node& node, const std::string& field) const;
  // An entry not in `allowed` is an error naming it (typos must not pass silently).
  void allowOnly(const YAML::Node& map, std::initializer_list<std::string_view> allowed, const std::string& prefix) const;

 private:
  YamlFile(YAML::Node root, std::string name) : root_(std::move(root)), name_(std::move(name)) {}
  template <class T>
  static const char* kindName() {
    if constexpr (std::is_same_v<T, bool>) return "true or false";
    else if constexpr (std::is_integral_v<T>) return "an integer";
    else if constexpr (std::is_floating_point_v<T>) return "a number";
    else return "a text value";
  }
  YAML::Node root_;
  std::string name_;
};

inline std::string joinField(const std::string& prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
}

}  // namespace sabci
