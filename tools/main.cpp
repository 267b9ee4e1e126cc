// The `cairn` command line: collects the registered subcommands, parses, runs one, and maps
// errors to SPEC §4's exit codes. Only this folder knows about argv, exit codes and stdout.

#include <algorithm>
#include <iostream>
#include <new>
#include <stdexcept>

#include "geometry/InputError.h"
#include "tools/Command.h"

namespace cairn::tools {

std::vector<RegisteredCommand>& commandRegistry() {
  static std::vector<RegisteredCommand> registry;
  return registry;
}

CommandRegistration::CommandRegistration(int order, CommandFactory factory) {
  commandRegistry().push_back({order, std::move(factory)});
}

}  // namespace cairn::tools

int main(int argc, char** argv) {
  using namespace cairn::tools;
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
    std::cerr << "cairn: " << e.what() << "\n";
    std::cerr << "Run with --help for more information.\n";
    return kUsage;
  }
  try {
    for (auto& [sub, run] : commands)
      if (sub->parsed()) return run();
  } catch (const cairn::InputError& e) {
    std::cerr << "cairn: " << e.what() << "\n";
    return kUsage;
  } catch (const std::bad_alloc&) {
    std::cerr << "cairn: out of memory; set a lower --max-memory or --max-states\n";
    return kLimit;
  } catch (const std::invalid_argument& e) {
    // Library preconditions a user can violate from the command line (e.g. --robot-width inf).
    std::cerr << "cairn: " << e.what() << "\n";
    return kUsage;
  } catch (const std::length_error& e) {
    std::cerr << "cairn: input too large: " << e.what() << "\n";
    return kUsage;
  }
  return kUsage;
}
