#pragma once
// How a subcommand plugs into the `cairn` binary: each tools/Cmd*.cpp registers itself with a
// static CommandRegistration, so adding a command touches no other file.
//
// Exit codes (SPEC §4): 0 holds, 1 fails (problems / counterexample), 2 usage or input error,
// 3 a resource limit was reached. Input errors are thrown as cairn::InputError and mapped to 2
// by main(); a command returns 0, 1 or 3 itself.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace cairn::tools {

enum ExitCode : int { kHolds = 0, kFails = 1, kUsage = 2, kLimit = 3 };

// Adds the subcommand (with its options) to `app` and returns what to run when it was chosen.
using CommandFactory = std::function<std::function<int()>(CLI::App& app)>;

struct CommandRegistration {
  // `order` fixes the order in `cairn --help`.
  CommandRegistration(int order, CommandFactory factory);
};

struct RegisteredCommand {
  int order;
  CommandFactory factory;
};
std::vector<RegisteredCommand>& commandRegistry();

}  // namespace cairn::tools
