#pragma once
// SIGINT and SIGTERM: the first asks every long loop to stop at its next safe point
// (verifier/Interrupt.h), so the command still prints how far it got (exit 3, and under --json a
// document with "limit": "interrupted"); a second one ends the process at once (exit 3), after
// removing any half-written output file and killing every child process (ABC) with its scratch
// file (verifier/ChildProcesses.h).

namespace cairn::tools {

void installSignalHandlers();

}  // namespace cairn::tools
