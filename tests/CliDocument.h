#pragma once
// What the command-line tests read back from a run: its JSON document, and paths quoted for the
// shell line that runs it.

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/CliRunner.h"

namespace cairn::test {

// `s` in single quotes, for a path in a command line passed to /bin/sh.
inline std::string q(const std::string& s) { return "'" + s + "'"; }

// The JSON document on stdout, which must parse.
inline nlohmann::json document(const CliResult& r) {
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  REQUIRE_NOTHROW(nlohmann::json::parse(r.out));
  return nlohmann::json::parse(r.out);
}

}  // namespace cairn::test
