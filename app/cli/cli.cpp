#include "cli.hpp"

#include <cctype>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "sabci/common/load_error.hpp"
#include "sabci/common/paths.hpp"

namespace sabci::cli {

std::optional<std::string> Args::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Args::get(const std::string& name, const std::string& fallback) const {
  return get(name).value_or(fallback);
}

double Args::number(const std::string& name, double fallback) const {
  const auto v = get(name);
  return v ? parseNumber(*v, "--" + name) : fallback;
}

double parseNumber(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty()) throw UsageError(what + ": '" + text + "' is not a number");
  return v;
}

std::vector<double> parseList(const std::string& text, const std::string& what, std::size_t n) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(parseNumber(item, what));
  if (out.size() != n) throw UsageError(what + ": expected " + std::to_string(n) + " comma-separated numbers");
  return out;
}

namespace {
bool isNegativeNumber(const std::string& s) {
  return s.size() > 1 && s[0] == '-' && (std::isdigit(static_cast<unsigned char>(s[1])) || s[1] == '.');
}
}  // namespace

std::string Command::help(const std::string& path) const {
  std::ostringstream os;
  os << path << " - " << summary << "\n\nusage: " << path;
  if (!subcommands.empty()) os << " COMMAND ...";
  if (!usage.empty()) os << " " << usage;
  os << "\n";
  if (!subcommands.empty()) {
    os << "\ncommands:\n";
    for (const auto& c : subcommands) {
      char line[256];
      std::snprintf(line, sizeof line, "  %-12s %s\n", c.name.c_str(), c.summary.c_str());
      os << line;
    }
    os << "\n'" << path << " COMMAND --help' explains a command.\n";
  }
  os << "\noptions:\n";
  auto all = options;
  all.push_back({"help", "", "show this help and exit"});
  for (const auto& o : all) {
    std::string left = "--" + o.name + (o.value_name.empty() ? "" : " " + o.value_name);
    char line[512];
    std::snprintf(line, sizeof line, "  %-24s %s\n", left.c_str(), o.help.c_str());
    os << line;
  }
  return os.str();
}

int Command::dispatch(const std::vector<std::string>& argv, const std::string& path) const {
  try {
    if (!subcommands.empty()) {
      if (argv.size() < 2 || argv[1] == "--help" || argv[1] == "-h" || argv[1] == "help") {
        const bool asked = argv.size() >= 2;
        (asked ? std::cout : std::cerr) << help(path);
        return asked ? kOk : kUsage;
      }
      if (argv[1] == "--version" && path == "sabci-cli") {
        std::cout << "sabci-cli " << paths::version() << "\ndata: " << paths::dataDir().string() << "\n";
        return kOk;
      }
      for (const auto& c : subcommands)
        if (c.name == argv[1])
          return c.dispatch(std::vector<std::string>(argv.begin() + 1, argv.end()), path + " " + c.name);
      throw UsageError("unknown command '" + argv[1] + "' (see '" + path + " --help')");
    }
    Args args;
    for (std::size_t i = 1; i < argv.size(); ++i) {
      const std::string& a = argv[i];
      if (a == "--help" || a == "-h") {
        std::cout << help(path);
        return kOk;
      }
      if (a.rfind("--", 0) == 0) {
        std::string opt_name = a.substr(2), value;
        const auto eq = opt_name.find('=');
        bool inline_value = eq != std::string::npos;
        if (inline_value) {
          value = opt_name.substr(eq + 1);
          opt_name = opt_name.substr(0, eq);
        }
        const Option* opt = nullptr;
        for (const auto& o : options)
          if (o.name == opt_name) opt = &o;
        if (!opt) throw UsageError("unknown option --" + opt_name + " (see '" + path + " --help')");
        if (!opt->value_name.empty() && !inline_value) {
          if (i + 1 >= argv.size()) throw UsageError("--" + opt_name + " needs a value " + opt->value_name);
          value = argv[++i];
        } else if (opt->value_name.empty() && inline_value) {
          throw UsageError("--" + opt_name + " takes no value");
        }
        args.values_[opt_name] = value;
      } else if (a.size() > 1 && a[0] == '-' && !isNegativeNumber(a)) {
        throw UsageError("unknown option " + a + " (see '" + path + " --help')");
      } else {
        args.positional_.push_back(a);
      }
    }
    const int n = static_cast<int>(args.positional_.size());
    if (n < minPositional || (maxPositional >= 0 && n > maxPositional))
      throw UsageError("wrong number of arguments\nusage: " + path + " " + usage);
    return run(args);
  } catch (const UsageError& e) {
    std::cerr << path << ": " << e.what() << "\n";
    return kUsage;
  } catch (const LoadError& e) {
    std::cerr << path << ": " << e.what() << "\n";
    return kUsage;
  }
}

}  // namespace sabci::cli
