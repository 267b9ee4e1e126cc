#pragma once
// What the command line does differently when a person watches: colour on the verdict words and
// one progress line rewritten in place. Only tools/ knows whether stdout and stderr are
// terminals, so the renderers in reports/ stay plain text and the same bytes go to files, pipes
// and --json.

#include <chrono>
#include <cstdio>
#include <string>

namespace cairn::tools {

// True when `stream` (stdout or stderr) is a terminal, NO_COLOR is unset or empty
// (https://no-color.org) and TERM is not "dumb". --json never asks: its document is never painted.
bool colourFor(std::FILE* stream);

// `text` with its verdict words painted with ANSI colours when `colour`: correct, valid, ok,
// PASS and "every run built the design" green; counterexample, INVALID, FAILED, FAIL and error
// red; incomplete and warning yellow. Only words in a verdict position are painted (after a
// design's name and colon, or as a whole line), never inside sentences. Unchanged otherwise.
std::string paintVerdicts(const std::string& text, bool colour);

// Writes `text` to stdout, painted when stdout is a terminal (colourFor).
void printText(const std::string& text);

// "cairn: error: ..." and "cairn: warning: ..." prefixes, painted when stderr is a terminal.
std::string errorPrefix();
std::string warningPrefix();

// A textual bar "[#####.....]" of `width` cells, `fraction` (clamped to [0, 1]) of them full.
std::string progressBar(double fraction, int width = 20);

// "4 s", "3 min", "2.5 h", "3 days", "40 years"; for estimates, so two digits at most.
std::string roughDuration(double seconds);

// Erases the progress line that is live on the terminal, if any; emit(), printText() and the
// error and warning printers call it, so that an answer or a message never lands beside a stale
// progress line.
void eraseProgress();

// One command's progress on stderr. On a terminal: one line, rewritten in place at most every
// 0.2 s and erased when the command ends (destructor or done()), so the answer on stdout is not
// interleaved with stale progress. Otherwise (a pipe, a log file): a whole line at most every
// `sparseSeconds`, the first after `delaySeconds`. Nothing is shown before `delaySeconds`, so
// commands that finish quickly stay silent.
//
// Thread-safety: show() may be called from any one thread at a time; the searches call their
// progress callbacks from one thread at a time.
class ProgressLine {
 public:
  explicit ProgressLine(std::string command, double delaySeconds = 1.0,
                        double sparseSeconds = 10.0);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  // Whether a line shown now would be printed (rate limit); a caller with an expensive message
  // asks first.
  bool due() const;
  // Prints "cairn <command>: <text>" if due.
  void show(const std::string& text);
  // Prints a line now whatever the rate (a phase change, a run finished), as a whole line even
  // on a terminal, erasing the live line first.
  void note(const std::string& text);
  // Erases the live line on a terminal.
  void done();

 private:
  using Clock = std::chrono::steady_clock;
  double sinceStart() const;

  std::string command_;
  double delay_, sparse_;
  bool terminal_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_{};
  bool shown_ = false;
};

}  // namespace cairn::tools
