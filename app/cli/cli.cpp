#include "cli.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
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

bool zeroPhaseFilter(const Args& a) {
  const std::string f = a.get("filter", "zero-phase");
  if (f != "zero-phase" && f != "causal") throw UsageError("--filter: expected zero-phase or causal, not '" + f + "'");
  return f == "zero-phase";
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

int exitFor(const Error& e) {
  switch (e.code) {
    case ErrorCode::kBadInput:
    case ErrorCode::kNotFound: return kUsage;
    case ErrorCode::kRefused:
    case ErrorCode::kUnreachable: return kRefused;
    default: return kRuntime;
  }
}

int fail(const Args& a, int status, const std::string& message) {
  std::cerr << a.path() << ": " << message << "\n";
  return status;
}

namespace {

// CLI11's help, with sabci's usage line ("usage: sabci-cli ik X Y Z [--urdf F] [--json]").
class Formatter final : public CLI::Formatter {
 public:
  explicit Formatter(std::shared_ptr<std::map<const CLI::App*, std::string>> usage) : usage_(std::move(usage)) {}
  std::string make_usage(const CLI::App* app, std::string name) const override {
    std::string path = name;
    for (const CLI::App* p = app->get_parent(); p; p = p->get_parent()) path = p->get_name() + " " + path;
    const auto it = usage_->find(app);
    std::string u = "\nusage: " + path;
    if (!app->get_subcommands([](const CLI::App*) { return true; }).empty()) u += " COMMAND ...";
    if (it != usage_->end() && !it->second.empty()) u += " " + it->second;
    return u + "\n";
  }
  std::string make_footer(const CLI::App* app) const override {
    if (app->get_subcommands([](const CLI::App*) { return true; }).empty()) return "";
    std::string path = app->get_name();
    for (const CLI::App* p = app->get_parent(); p; p = p->get_parent()) path = p->get_name() + " " + path;
    return "\n'" + path + " COMMAND --help' explains a command.\n";
  }

 private:
  std::shared_ptr<std::map<const CLI::App*, std::string>> usage_;
};

// An integer >= 0 (a count, a seed, a run number).
const CLI::Validator kCountCheck(
    [](std::string& v) -> std::string {
      unsigned long long n = 0;
      const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
      return ec == std::errc() && end == v.data() + v.size() ? "" : "'" + v + "' is not an integer >= 0";
    },
    "");  // no description: the help shows the value's own name
// An integer >= 1.
const CLI::Validator kOrdinalCheck(
    [](std::string& v) -> std::string {
      unsigned long long n = 0;
      const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
      return ec == std::errc() && end == v.data() + v.size() && n >= 1 ? "" : "'" + v + "' is not a whole number from 1";
    },
    "");
// A file or folder that is there. An input may name an XDF file's stream ("rec.xdf#EEG") and, for
// evaluate, the recordings of one session joined by '+': each part must be there.
std::string missingInput(const std::string& v) {
  std::stringstream parts(v);
  for (std::string part; std::getline(parts, part, '+');) {
    std::error_code ec;
    if (std::filesystem::exists(part, ec)) continue;
    const auto hash = part.rfind('#');
    if (hash != std::string::npos && std::filesystem::exists(part.substr(0, hash), ec)) continue;
    return part + ": no such file or folder";
  }
  return v.empty() ? "an empty name is no file or folder" : "";
}
const CLI::Validator kInputCheck([](std::string& v) { return missingInput(v); }, "");
// A finite real number.
const CLI::Validator kNumberCheck(
    [](std::string& v) -> std::string {
      double x = 0;
      const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
      return ec == std::errc() && end == v.data() + v.size() && std::isfinite(x) ? "" : "'" + v + "' is not a number";
    },
    "");

// What one command of the tree collects while CLI11 parses.
struct Parsed {
  const Command* command = nullptr;
  CLI::App* app = nullptr;
  std::string path;
  std::map<std::string, std::string> values;   // valued options
  std::map<std::string, CLI::Option*> options;  // every option, to ask whether it was given
  std::vector<std::string> positional;
};

struct Tree {
  CLI::App app;
  std::vector<std::unique_ptr<Parsed>> all;  // the root last
  std::shared_ptr<std::map<const CLI::App*, std::string>> usage = std::make_shared<std::map<const CLI::App*, std::string>>();
  std::shared_ptr<Formatter> formatter = std::make_shared<Formatter>(usage);
  Tree(const Command& c, const std::string& path);
  void build(const Command& c, CLI::App& app, const std::string& path);
};

Tree::Tree(const Command& c, const std::string& path) : app(c.summary, path) { build(c, app, path); }

void Tree::build(const Command& c, CLI::App& node, const std::string& path) {
  auto p = std::make_unique<Parsed>();
  p->command = &c;
  p->app = &node;
  p->path = path;
  (*usage)[&node] = c.usage;
  node.formatter(formatter);
  node.set_help_flag("--help,-h", "show this help and exit");
  for (const auto& o : c.options) {
    CLI::Option* opt = nullptr;
    if (o.value_name.empty()) {
      opt = node.add_flag("--" + o.name, o.help);
    } else {
      opt = node.add_option("--" + o.name, p->values[o.name], o.help)->type_name(o.value_name);
      opt->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
      if (o.check == Check::kNumber) opt->check(kNumberCheck);
      if (o.check == Check::kCount) opt->check(kCountCheck);
      if (o.check == Check::kOrdinal) opt->check(kOrdinalCheck);
      if (o.check == Check::kInput) opt->check(kInputCheck);
    }
    p->options[o.name] = opt;
  }
  // positionals are named by the usage line; hidden from CLI11's option list. A command with
  // both (timing RECORDING..., timing check): a subcommand's name is the subcommand.
  if (c.maxPositional != 0) node.add_option("args", p->positional, "")->expected(0, -1)->group("");
  for (const auto& sub : c.subcommands) build(sub, *node.add_subcommand(sub.name, sub.summary), path + " " + sub.name);
  all.push_back(std::move(p));
}

}  // namespace

std::string Command::help(const std::string& path) const { return Tree(*this, path).app.help(); }

int Command::dispatch(const std::vector<std::string>& argv, const std::string& path) const {
  Tree tree(*this, path);
  CLI::App& app = tree.app;
  const auto& all = tree.all;
  const auto& top = all.back()->options;  // the root's --version
  CLI::Option* version = top.count("version") ? top.at("version") : nullptr;
  // the command that was chosen: the deepest app CLI11 parsed
  auto chosen = [&]() -> Parsed* {
    Parsed* deepest = all.back().get();  // this command (built last)
    for (bool deeper = true; deeper;) {
      deeper = false;
      for (const auto& p : all)
        if (p->app->get_parent() == deepest->app && p->app->parsed()) deepest = p.get(), deeper = true;
    }
    return deepest;
  };
  try {
    std::vector<std::string> rest(argv.rbegin(), argv.rend() - 1);  // CLI11 takes them reversed
    app.parse(rest);
  } catch (const CLI::CallForHelp&) {
    std::cout << chosen()->app->help();
    return kOk;
  } catch (const CLI::ParseError& e) {
    Parsed* at = chosen();
    std::cerr << at->path << ": " << e.what() << " (see '" << at->path << " --help')\n";
    return kUsage;
  }
  if (version && version->count() > 0) {
    std::cout << "sabci-cli " << paths::version() << "\ndata: " << paths::dataDir().string() << "\n";
    return kOk;
  }
  Parsed* at = chosen();
  const Command& c = *at->command;
  if (!c.run) {  // a group without its command
    std::cerr << at->app->help();
    return kUsage;
  }
  try {
    Args args;
    for (const auto& [option, opt] : at->options)
      if (opt->count() > 0) args.values_[option] = at->values.count(option) ? at->values.at(option) : "";
    args.positional_ = at->positional;
    args.path_ = at->path;
    const int n = static_cast<int>(args.positional_.size());
    if (n < c.minPositional || (c.maxPositional >= 0 && n > c.maxPositional))
      throw UsageError("wrong number of arguments\nusage: " + at->path + " " + c.usage);
    if (c.positionalInputs)
      for (const auto& p : args.positional_)
        if (const std::string missing = missingInput(p); !missing.empty()) throw UsageError(missing);
    return c.run(args);
  } catch (const UsageError& e) {
    std::cerr << at->path << ": " << e.what() << "\n";
    return kUsage;
  } catch (const LoadError& e) {
    std::cerr << at->path << ": " << e.what() << "\n";
    return kUsage;
  } catch (const std::exception& e) {  // a device or I/O failure thrown on the way
    std::cerr << at->path << ": " << e.what() << "\n";
    return kRuntime;
  }
}

bool StatusLine::wanted(const Args& a) { return !a.json() && !a.has("quiet") && ::isatty(STDERR_FILENO); }

StatusLine::~StatusLine() {
  if (shown_) std::fputc('\n', stderr);
}

void StatusLine::show(const std::string& text) {
  std::fprintf(stderr, "\r%s   ", text.c_str());
  std::fflush(stderr);
  shown_ = true;
}

}  // namespace sabci::cli
