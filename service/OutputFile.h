#pragma once
// Every file cairn writes goes through here, so that an output path never damages what stands
// there when it is not ours to replace (cairn often runs as root on lab machines):
// - a regular file or a new path: written to a temporary file in the same directory, fsynced and
//   renamed into place, so no reader sees a half-written file and a failure leaves the old one;
// - a regular file with other hard links: rewritten in place, so that every name keeps it;
// - a symbolic link: followed, and its target replaced as above (the link stays a link);
// - a character or block device, a FIFO or a socket: opened and written directly, never replaced;
// - a directory, or a path whose directory is missing or read-only: an InputError.
// The temporary file of a write in progress is removed when a second signal ends the process.

#include <string>

namespace cairn::service {

// Throws InputError (naming `option`) unless `path` can be written as above. Commands call it
// for every output path before any long computation, so an impossible -o fails at once.
void checkOutputPath(const std::string& path, const std::string& option);

// The same for an output directory: it may exist (a directory, writable) or be creatable.
void checkOutputDirectory(const std::string& path, const std::string& option);

// Creates the directory (and its parents) when missing; an InputError when it cannot.
void makeOutputDirectory(const std::string& path);

// Writes `text` to `path` as described above. Throws InputError when it cannot; on failure no
// temporary file is left and a regular file at `path` is unchanged.
void writeOutputFile(const std::string& path, const std::string& text);

// For a signal handler (async-signal-safe): removes the temporary file being written, if any.
void removePendingTemporaryFile() noexcept;

}  // namespace cairn::service
