#pragma once
// Open MPI for `verify --mpi` and `sweep --mpi` (README, "Beyond one machine"). MPI is started
// only when the command line holds --mpi, so a run without it never touches MPI (no MPI_Init,
// nothing for a user or a test to notice); under mpirun every rank runs the same command, rank 0
// alone prints. Open MPI itself is in a module (tools/MpiBackend.h) that only --mpi loads.

#include <string>

#include "verifier/Communicator.h"

namespace cairn::tools::mpi {

// Whether this cairn was built with MPI (CMake option CAIRN_MPI and Open MPI found).
bool available();

// Calls MPI_Init when argv holds --mpi and this cairn has MPI; afterwards sends the standard
// output and error of every rank but 0 to /dev/null. Call once, first thing in main.
void startIfAsked(int* argc, char*** argv);

// Whether startIfAsked() started MPI.
bool started();

// For a command run with --mpi: returns when MPI started; otherwise throws why not (the
// ModuleUnavailable of tools/FeatureModule.h when its module did not load, else an InputError).
void requireStarted();

// The ranks of mpirun (MPI_COMM_WORLD). \pre started()
verifier::Communicator& world();

// MPI_Finalize when started; every rank calls it at the end of main.
void finish();

// The ranks of mpirun that share this machine (the memory default is divided among them).
// \pre started()
int ranksOnThisMachine();

// Ends every rank at once (MPI_Abort with `code`) after writing "cairn: rank R: message" to this
// rank's own standard error (even on a rank whose output goes to /dev/null): for a failure on
// some ranks only, which would otherwise leave the others waiting in a collective for ever.
// \pre started()
[[noreturn]] void abortAll(int code, const std::string& message);

}  // namespace cairn::tools::mpi
