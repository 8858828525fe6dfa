#pragma once
// The one exception type of sabci: thrown by loaders of files (rig, protocol, model, URDF)
// and by command-line parsing. what() reads "file:line: field: problem".
#include <stdexcept>
#include <string>

namespace sabci {

class LoadError : public std::runtime_error {
 public:
  LoadError(const std::string& file, int line, const std::string& field, const std::string& problem);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string problem_;
};

}  // namespace sabci
