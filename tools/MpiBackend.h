#pragma once
// What tools/Mpi.cpp calls of Open MPI: a table of functions in the module cairn-mpi.so
// (tools/MpiModule.cpp), opened only when the command line holds --mpi, so that no other command
// loads Open MPI's libraries (libmpi, open-rte, open-pal, hwloc, libevent, ...).

#include "verifier/Communicator.h"

namespace cairn::tools::mpi {

struct MpiBackend {
  unsigned abi = 0;  // kMpiBackendAbi of the module's build; a loader refuses another value
  // MPI_Init_thread (funneled) and the communicator of MPI_COMM_WORLD, valid until finish().
  verifier::Communicator* (*start)(int* argc, char*** argv) = nullptr;
  // Destroys the communicator, then MPI_Finalize.
  void (*finish)() = nullptr;
  int (*ranksOnThisMachine)() = nullptr;
  void (*abort)(int code) = nullptr;  // MPI_Abort on every rank
};

inline constexpr unsigned kMpiBackendAbi = 1;

// The module's entry point: the C name a loader looks up, returning its table.
inline constexpr const char* kMpiBackendEntry = "cairn_mpi_backend";

}  // namespace cairn::tools::mpi
