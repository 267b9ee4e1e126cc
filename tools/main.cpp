// The `cairn` command line: collects the registered subcommands, parses, runs one, and maps
// errors to SPEC §4's exit codes. Only this folder knows about argv, exit codes and stdout.

#include <algorithm>
#include <iostream>
#include <new>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/InputError.h"
#include "reports/Escape.h"
#include "reports/VerifyReport.h"
#include "service/BlockingIo.h"
#include "tools/Command.h"
#include "tools/CommandSupport.h"
#include "tools/FeatureModule.h"
#include "tools/Mpi.h"
#include "tools/OptionChecks.h"
#include "tools/Signals.h"
#include "tools/Terminal.h"
#include "verifier/Interrupt.h"
#include "verifier/ThreadTeam.h"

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
  cairn::tools::eraseProgress();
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

// A signal while a FIFO or a device was being waited for (service/BlockingIo.h): stopped before
// an answer, as at any other safe point (SPEC §4.1).
int interruptedWhileBlocked(bool json, const CLI::App* sub,
                            const cairn::tools::InterruptedWhileBlocked& e) {
  cairn::tools::eraseProgress();
  std::cerr << "cairn: " << e.what() << "; stopped, no result\n";
  if (json)
    cairn::tools::printJson({{"command", sub ? sub->get_name() : ""},
                             {"verdict", "incomplete"},
                             {"limit", "interrupted"},
                             {"waiting_for", e.path()}});
  return kLimit;
}

// Levenshtein distance, for "did you mean" on a misspelled subcommand.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// "unknown subcommand 'valdate'; did you mean validate?": the nearest name within a third of
// its length (or sharing the typed prefix), else the list of subcommands.
std::string unknownSubcommand(const std::string& typed, const std::vector<std::string>& names) {
  std::string best;
  std::size_t bestDistance = typed.size();
  for (const auto& n : names) {
    const std::size_t d = n.rfind(typed, 0) == 0 ? 1 : editDistance(typed, n);
    if (d < bestDistance) bestDistance = d, best = n;
  }
  std::string text = "unknown subcommand '" + typed + "'";
  if (!best.empty() && bestDistance <= std::max<std::size_t>(2, best.size() / 3))
    return text + "; did you mean " + best + "?";
  text += "; the subcommands are";
  for (const auto& n : names) text += " " + n;
  return text;
}

}  // namespace

namespace {

int runCairn(int argc, char** argv) {
  using namespace cairn::tools;
  installSignalHandlers();
  // Run by a path (build/cairn, ./cairn): the printed hints name that path, which works where
  // `cairn` is not on PATH; run by its name, they say `cairn`.
  if (argc > 0 && std::string_view(argv[0]).find('/') != std::string_view::npos)
    cairn::reports::setProgramName(cairn::reports::shellWord(argv[0]));
  bool json = false;
  for (int i = 1; i < argc; ++i) json = json || std::string(argv[i]) == "--json";
  CLI::App app{
      "cairn: plan and verify the order in which robots assemble 2-D structures from square "
      "blocks (Werfel et al., ICRA 2006)",
      "cairn"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "cairn " CAIRN_VERSION);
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
  guardIntegerOptions(app);
  std::vector<std::string> names;
  for (const auto& [sub, run] : commands) names.push_back(sub->get_name());
  // `cairn help [CMD]` and `-V` as people type them; a first word that names no subcommand is
  // refused with the nearest one instead of CLI11's "A subcommand is required".
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && args[0] == "help") {
    args.erase(args.begin());
    args.push_back("--help");
  }
  for (auto& a : args)
    if (a == "-V") a = "--version";
  if (!args.empty() && !args[0].empty() && args[0][0] != '-' &&
      std::find(names.begin(), names.end(), args[0]) == names.end()) {
    const int code = inputError(json, "usage", unknownSubcommand(args[0], names), nullptr);
    std::cerr << "Run `cairn --help` for the list.\n";
    return code;
  }
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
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
  } catch (const UsageError& e) {
    return inputError(json, "usage", e.what(), nullptr);
  } catch (const cairn::InputError& e) {
    return inputError(json, "input", e.what(), &e);
  } catch (const cairn::verifier::ThreadStartError& e) {
    // Asked for more threads than the system gives (verifier/ThreadTeam.h): the request is what
    // the user can change.
    const cairn::InputError error("--threads", 0, 0, e.what());
    return inputError(json, "input", error.what(), &error);
  } catch (const cairn::tools::InterruptedWhileBlocked& e) {
    return interruptedWhileBlocked(json, chosen, e);
  } catch (const ModuleUnavailable& e) {
    // A module of this cairn is missing or broken (tools/FeatureModule.h): the installation,
    // not the input, is at fault; still one error document and exit code 2.
    return inputError(json, "environment", e.what(), nullptr);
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

}  // namespace

int main(int argc, char** argv) {
  // MPI first (it may rewrite argv), and only for --mpi (tools/Mpi.h).
  cairn::tools::mpi::startIfAsked(&argc, &argv);
  const int code = runCairn(argc, argv);
  cairn::tools::mpi::finish();
  return code;
}
