#include "tools/Terminal.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <regex>
#include <utility>
#include <vector>

namespace cairn::tools {

namespace {

constexpr const char* kGreen = "\x1b[32m";
constexpr const char* kRed = "\x1b[1;31m";
constexpr const char* kYellow = "\x1b[33m";
constexpr const char* kReset = "\x1b[0m";

// Each pattern's second group is the verdict word; the first and third are kept as they are.
// Anchored to the verdict positions of the renderers in reports/ (a header's "): word", a
// validation's "name: word,", a plan's "plan: word", a finding's "(a) word"), so that the same
// words inside explanations are left alone.
struct Paint {
  std::regex pattern;
  const char* colour;
};

const std::vector<Paint>& paints() {
  static const std::vector<Paint> table = [] {
    const auto re = [](const char* p) { return std::regex(p, std::regex::multiline); };
    return std::vector<Paint>{
        {re(R"((\): )(correct)(:|,|\n|$))"), kGreen},
        {re(R"((\): )(counterexample)(,|:|\n|$))"), kRed},
        {re(R"((\): )(incomplete)(,|:|\n|$))"), kYellow},
        {re(R"((^\S[^\n]*?: )(valid)(, ))"), kGreen},
        {re(R"((^\S[^\n]*?: )(INVALID)(, ))"), kRed},
        {re(R"((robots: )(ok)(: ))"), kGreen},
        {re(R"((robots: )(FAILED)(: ))"), kRed},
        {re(R"((^plan: )(ok)(\n|$))"), kGreen},
        {re(R"((^plan: )(FAILED)(\n|$))"), kRed},
        {re(R"((^  \([a-z]\) )(PASS)(  ))"), kGreen},
        {re(R"((^  \([a-z]\) )(FAIL)(  ))"), kRed},
        {re(R"((^)(every run built the design)(\n|$))"), kGreen},
        {re(R"((^)(incomplete)(: ))"), kYellow},
    };
  }();
  return table;
}

// Whether stderr's current line is a progress line without its newline. One per process: there
// is one stderr.
bool liveLine = false;

std::string painted(const char* colour, const std::string& word) {
  return std::string(colour) + word + kReset;
}

}  // namespace

bool colourFor(std::FILE* stream) {
  if (!isatty(fileno(stream))) return false;
  if (const char* no = std::getenv("NO_COLOR"); no && *no) return false;
  if (const char* term = std::getenv("TERM"); term && std::strcmp(term, "dumb") == 0) return false;
  return true;
}

std::string paintVerdicts(const std::string& text, bool colour) {
  if (!colour) return text;
  std::string out = text;
  for (const auto& p : paints())
    out = std::regex_replace(out, p.pattern, "$1" + painted(p.colour, "$2") + "$3");
  return out;
}

void eraseProgress() {
  if (!liveLine) return;
  std::fprintf(stderr, "\r\x1b[K");
  std::fflush(stderr);
  liveLine = false;
}

void printText(const std::string& text) {
  eraseProgress();
  std::cout << paintVerdicts(text, colourFor(stdout)) << std::flush;
}

std::string errorPrefix() {
  eraseProgress();
  return colourFor(stderr) ? std::string("cairn: ") + painted(kRed, "error") + ": "
                           : "cairn: error: ";
}

std::string warningPrefix() {
  eraseProgress();
  return colourFor(stderr) ? std::string("cairn: ") + painted(kYellow, "warning") + ": "
                           : "cairn: warning: ";
}

std::string progressBar(double fraction, int width) {
  if (!(fraction >= 0)) fraction = 0;
  if (fraction > 1) fraction = 1;
  const int full = static_cast<int>(std::lround(fraction * width));
  return "[" + std::string(full, '#') + std::string(width - full, '.') + "]";
}

std::string roughDuration(double seconds) {
  const auto two = [](double v, const char* unit) {
    char buf[48];
    std::snprintf(buf, sizeof buf, v < 10 ? "%.1f %s" : "%.0f %s", v, unit);
    return std::string(buf);
  };
  if (!(seconds >= 0)) return "unknown";
  if (seconds < 90) return two(seconds, "s");
  if (seconds < 90 * 60) return two(seconds / 60, "min");
  if (seconds < 48 * 3600) return two(seconds / 3600, "h");
  if (seconds < 730 * 86400) return two(seconds / 86400, "days");
  if (seconds > 1e12) return "longer than the age of the universe";
  return two(seconds / (365.25 * 86400), "years");
}

ProgressLine::ProgressLine(std::string command, double delaySeconds, double sparseSeconds)
    : command_(std::move(command)),
      delay_(delaySeconds),
      sparse_(sparseSeconds),
      terminal_(isatty(STDERR_FILENO) != 0) {
  // CAIRN_PROGRESS_DELAY=0 shows progress from the start: for scripts that log it, and for the
  // tests, which cannot wait for a slow search.
  if (const char* d = std::getenv("CAIRN_PROGRESS_DELAY"); d && *d) {
    char* end = nullptr;
    const double v = std::strtod(d, &end);
    if (end && *end == '\0' && v >= 0 && std::isfinite(v)) delay_ = v;
  }
}

ProgressLine::~ProgressLine() { done(); }

double ProgressLine::sinceStart() const {
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

bool ProgressLine::due() const {
  if (sinceStart() < delay_) return false;
  if (!shown_) return true;
  const double since = std::chrono::duration<double>(Clock::now() - last_).count();
  return since >= (terminal_ ? 0.2 : sparse_);
}

void ProgressLine::show(const std::string& text) {
  if (!due()) return;
  last_ = Clock::now();
  shown_ = true;
  const std::string line = "cairn " + command_ + ": " + text;
  if (terminal_) {
    // \r and "erase to the end of the line" keep one line; a line wider than the terminal would
    // wrap and leave its first part behind, so the texts are kept short.
    std::fprintf(stderr, "\r\x1b[K%s", line.c_str());
    liveLine = true;
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

void ProgressLine::note(const std::string& text) {
  done();
  std::fprintf(stderr, "cairn %s: %s\n", command_.c_str(), text.c_str());
  std::fflush(stderr);
}

void ProgressLine::done() { eraseProgress(); }

}  // namespace cairn::tools
