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

#include "geometry/InputError.h"

namespace cairn::tools {

enum ExitCode : int { kHolds = 0, kFails = 1, kUsage = 2, kLimit = 3 };

// An option missing or in a combination the command cannot take, found after CLI11 parsed the
// line: the same exit code as an input error, but SPEC §4.1's error kind "usage", as CLI11's
// own refusals have.
class UsageError : public InputError {
 public:
  UsageError(const std::string& option, const std::string& message)
      : InputError(option, 0, 0, message) {}
};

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
