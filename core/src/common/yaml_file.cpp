#include "common/yaml_file.hpp"

#include <fstream>
#include <sstream>

namespace sabci {

YamlFile YamlFile::parse(const std::string& text, const std::string& name) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root || root.IsNull()) throw LoadError(name, 1, "", "the file is empty");
    return YamlFile(root, name);
  } catch (const YAML::Exception& e) {
    throw LoadError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "not valid YAML: " + e.msg);
  }
}

std::string YamlFile::readText(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw LoadError(path.string(), 0, "", "cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

YamlFile YamlFile::load(const std::filesystem::path& path) { return parse(readText(path), path.string()); }

YAML::Node YamlFile::require(const YAML::Node& map, const std::string& key, const std::string& field) const {
  requireMap(map, field.substr(0, field.rfind('.') == std::string::npos ? 0 : field.rfind('.')));
  const YAML::Node n = map[key];
  if (!n) fail(map, field, "missing");
  return n;
}

void YamlFile::requireMap(const YAML::Node& node, const std::string& field) const {
  if (!node.IsMap()) fail(node, field.empty() ? "(top level)" : field, "expected a map of fields");
}

void YamlFile::allowOnly(const YAML::Node& map, std::initializer_list<std::string_view> allowed,
                         const std::string& prefix) const {
  requireMap(map, prefix);
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    bool known = false;
    for (auto a : allowed) known = known || a == key;
    if (!known) {
      std::string list;
      for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(kv.first, joinField(prefix, key), "unknown field (known: " + list + ")");
    }
  }
}

}  // namespace sabci
