#include "sabci/common/load_error.hpp"

namespace sabci {
namespace {
std::string compose(const std::string& file, int line, const std::string& field, const std::string& problem) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  if (!field.empty()) s += field + ": ";
  return s + problem;
}
}  // namespace

LoadError::LoadError(const std::string& file, int line, const std::string& field, const std::string& problem)
    : std::runtime_error(compose(file, line, field, problem)), file_(file), line_(line), field_(field), problem_(problem) {}

}  // namespace sabci
