#pragma once
// Runs the built `cairn` binary as a user would, capturing stdout, stderr and the exit code.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace cairn::test {

struct CliResult {
  int exitCode = -1;
  std::string out;
  std::string err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// `args` is passed to /bin/sh as is: quote paths that need it.
inline CliResult runCairn(const std::string& args) {
  static int counter = 0;
  const std::string base = "/tmp/cairn_test_" + std::to_string(::getpid()) + "_" +
                           std::to_string(counter++);
  const std::string cmd = std::string("'") + CAIRN_BINARY + "' " + args + " >" + base +
                          ".out 2>" + base + ".err </dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  std::remove((base + ".out").c_str());
  std::remove((base + ".err").c_str());
  return r;
}

inline std::string sourcePath(const std::string& relative) {
  return std::string(CAIRN_SOURCE_DIR) + "/" + relative;
}

}  // namespace cairn::test
