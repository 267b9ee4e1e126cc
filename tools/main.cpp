// The `cairn` command line: collects the registered subcommands, parses, runs one, and maps
// errors to SPEC §4's exit codes. Only this folder knows about argv, exit codes and stdout.

#include <algorithm>
#include <iostream>
#include <new>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <string>

#include "geometry/InputError.h"
#include "tools/Command.h"
#include "tools/CommandSupport.h"
#include "tools/Signals.h"
#include "verifier/Interrupt.h"

namespace cairn::tools {

std::vector<RegisteredCommand>& commandRegistry() {
  static std::vector<RegisteredCommand> registry;
  return registry;
}

CommandRegistration::CommandRegistration(int order, CommandFactory factory) {
  commandRegistry().push_back({order, std::move(factory)});
}

}  // namespace cairn::tools

namespace {

using cairn::tools::kLimit;
using cairn::tools::kUsage;

// SPEC §4.1: under --json an input or usage error is still one document on stdout.
int inputError(bool json, const std::string& kind, const std::string& text,
               const cairn::InputError* e) {
  std::cerr << "cairn: " << text << "\n";
  if (json) {
    nlohmann::json error = {{"kind", kind},
                            {"message", e ? e->message() : text},
                            {"file", nullptr},
                            {"line", nullptr},
                            {"column", nullptr}};
    if (e && !e->file().empty()) error["file"] = e->file();
    if (e && e->line() > 0) error["line"] = e->line();
    if (e && e->column() > 0) error["column"] = e->column();
    cairn::tools::printJson({{"error", error}});
  }
  return kUsage;
}

// Memory ran out outside the engines' own accounting (they stop cleanly before their limit):
// still an answer, "incomplete" for the memory limit (SPEC §4.1).
int outOfMemory(bool json, const CLI::App* sub) {
  const bool hasLimit = sub && sub->get_option_no_throw("--max-memory") != nullptr;
  std::cerr << "cairn: out of memory before an answer"
            << (hasLimit ? "; set a lower --max-memory" : "") << "\n";
  if (json)
    cairn::tools::printJson({{"command", sub ? sub->get_name() : ""},
                             {"verdict", "incomplete"},
                             {"limit", "memory"}});
  return kLimit;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cairn::tools;
  installSignalHandlers();
  bool json = false;
  for (int i = 1; i < argc; ++i) json = json || std::string(argv[i]) == "--json";
  CLI::App app{
      "cairn: plan and verify the order in which robots assemble 2-D structures from square "
      "blocks (Werfel et al., ICRA 2006)",
      "cairn"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "cairn 0.1.0");
  auto& registry = commandRegistry();
  std::sort(registry.begin(), registry.end(),
            [](const RegisteredCommand& a, const RegisteredCommand& b) { return a.order < b.order; });
  std::vector<std::pair<CLI::App*, std::function<int()>>> commands;
  for (auto& r : registry) {
    const std::size_t before = app.get_subcommands({}).size();
    auto run = r.factory(app);
    auto subs = app.get_subcommands({});
    if (subs.size() > before) commands.emplace_back(subs.back(), std::move(run));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const int code = inputError(json, "usage", e.what(), nullptr);
    std::cerr << "Run with --help for more information.\n";
    return code;
  }
  CLI::App* chosen = nullptr;
  try {
    for (auto& [sub, run] : commands)
      if (sub->parsed()) {
        chosen = sub;
        return run();
      }
  } catch (const cairn::InputError& e) {
    return inputError(json, "input", e.what(), &e);
  } catch (const std::bad_alloc&) {
    return outOfMemory(json, chosen);
  } catch (const std::invalid_argument& e) {
    // Library preconditions a user can violate from the command line.
    return inputError(json, "input", e.what(), nullptr);
  } catch (const std::length_error& e) {
    return inputError(json, "input", std::string("input too large: ") + e.what(), nullptr);
  } catch (const std::exception& e) {
    // Nothing may end in an abort; an error we did not foresee is still reported, as ours.
    return inputError(json, "internal", std::string("internal error: ") + e.what(), nullptr);
  }
  return kUsage;
}
