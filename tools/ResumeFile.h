#pragma once
// Reading back what a run left to be continued (`verify --resume FILE`, a sweep's
// DIR/sweep-state.json): only a regular file is such a thing. A directory, a device, a FIFO or a
// socket is refused before it is read (a FIFO without a writer would block, a device may never
// end), and so is an empty file, so that a path that holds no checkpoint is an input error and
// never a silent fresh start.

#include <string>

namespace cairn::tools {

// The bytes of the regular file at `path` (symbolic links followed). Throws InputError naming
// `path` and saying what it is instead (missing, a directory, a FIFO, ..., empty, unreadable);
// `what` names the thing expected, e.g. "a checkpoint".
std::string readResumeFile(const std::string& path, const std::string& what);

}  // namespace cairn::tools
