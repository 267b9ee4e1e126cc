#pragma once
// SIGINT and SIGTERM: the first asks every long loop to stop at its next safe point
// (verifier/Interrupt.h), so the command still prints how far it got (exit 3, and under --json a
// document with "limit": "interrupted"). Signals that arrive within a second of that first one
// are the same request (SPEC §4.2: GNU `timeout` signals the child and then its process group, and
// a shell's Ctrl-C reaches every process of the job), so they are ignored. One that comes later is
// a user insisting after cairn said it is stopping: it ends the process at once (exit 3), after
// removing any half-written output file and killing every child process (ABC) with its scratch
// file (verifier/ChildProcesses.h).

namespace cairn::tools {

// Signals within this many nanoseconds of the first count as one request to stop.
inline constexpr long long kSignalRepeatWindowNs = 1'000'000'000;

void installSignalHandlers();

}  // namespace cairn::tools
