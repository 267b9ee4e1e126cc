#include "tools/Mpi.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <iostream>
#include <stdexcept>

#include "geometry/InputError.h"
#include "tools/FeatureModule.h"
#include "tools/MpiBackend.h"

namespace cairn::tools::mpi {
namespace {

[[maybe_unused]] bool asked(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--mpi") == 0) return true;
  return false;
}

// The module's table once startIfAsked() has loaded it and started MPI; null otherwise.
const MpiBackend*& backend() {
  static const MpiBackend* table = nullptr;
  return table;
}

verifier::Communicator*& worldPtr() {
  static verifier::Communicator* w = nullptr;
  return w;
}

// Why --mpi was asked for and MPI did not start (the module could not be loaded).
std::exception_ptr& startFailure() {
  static std::exception_ptr failure;
  return failure;
}

// The standard error this rank was started with (before /dev/null replaced it on ranks > 0).
int& originalStderr() {
  static int fd = STDERR_FILENO;
  return fd;
}

#if CAIRN_HAVE_MPI
const MpiBackend& load() {
  return openModuleTable<MpiBackend>(
      "--mpi", CAIRN_MPI_MODULE, kMpiBackendEntry, /*global=*/true, kMpiBackendAbi,
      [](const MpiBackend& t) { return t.start && t.finish && t.ranksOnThisMachine && t.abort; });
}
#endif

}  // namespace

bool available() { return CAIRN_HAVE_MPI != 0; }

bool started() { return backend() != nullptr; }

#if CAIRN_HAVE_MPI

void startIfAsked(int* argc, char*** argv) {
  if (!asked(*argc, *argv)) return;
  // Nothing here may throw (main has not reached its handlers yet): a module that does not load
  // is reported by requireStarted(), when the command checks its options.
  const MpiBackend* table = nullptr;
  try {
    table = &load();
  } catch (...) {
    startFailure() = std::current_exception();
    return;
  }
  worldPtr() = table->start(argc, argv);
  backend() = table;
  if (worldPtr()->rank() != 0) {
    std::fflush(stdout);
    std::fflush(stderr);
    originalStderr() = ::dup(STDERR_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) {
      ::dup2(null, STDOUT_FILENO);
      ::dup2(null, STDERR_FILENO);
      ::close(null);
    }
  }
}

#else

void startIfAsked(int*, char***) {}

#endif

void requireStarted() {
  if (started()) return;
  if (startFailure()) std::rethrow_exception(startFailure());
  throw InputError("--mpi", 0, 0, "MPI did not start");
}

verifier::Communicator& world() {
  if (!started()) throw std::logic_error("MPI was not started");
  return *worldPtr();
}

void finish() {
  if (!started()) return;
  std::cout.flush();
  std::cerr.flush();
  std::fflush(stdout);
  std::fflush(stderr);
  worldPtr() = nullptr;
  backend()->finish();
  backend() = nullptr;
}

int ranksOnThisMachine() { return started() ? backend()->ranksOnThisMachine() : 1; }

void abortAll(int code, const std::string& message) {
  if (started()) {
    const std::string line =
        "cairn: rank " + std::to_string(worldPtr()->rank()) + ": " + message + "\n";
    if (::write(originalStderr(), line.data(), line.size()) < 0) {
      // Nothing else to tell: the abort below ends the run either way.
    }
    backend()->abort(code);
  }
  std::_Exit(code);
}

}  // namespace cairn::tools::mpi
