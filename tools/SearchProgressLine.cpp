#include "tools/SearchProgressLine.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "tools/Terminal.h"
#include "verifier/SearchEstimate.h"

namespace cairn::tools {

namespace {

// A warning needs even the low estimate to miss a limit by this factor: a false "cannot finish"
// would send users away from searches that end.
constexpr double kWarnMargin = 2;
// Beyond this ratio of the best guess to the low estimate, the progress line gives both.
constexpr double kWideEstimate = 10;

struct State {
  SearchProgressSetup setup;
  ProgressLine line;
  bool warned = false;

  explicit State(SearchProgressSetup s) : setup(std::move(s)), line(setup.command) {}

  void warn(const verifier::SearchProgress& p, double states, double rate) {
    if (warned || p.states < 100000) return;
    const double bytesPerState = p.memoryBytes / std::max(1.0, static_cast<double>(p.states));
    const double bytes = states * bytesPerState;
    const double seconds = rate > 0 ? (states - p.states) / rate : 0;
    std::string limit;
    if (setup.maxStates && states > kWarnMargin * setup.maxStates)
      limit = "--max-states " + std::to_string(setup.maxStates);
    else if (setup.maxMemoryBytes && bytes > kWarnMargin * setup.maxMemoryBytes)
      limit = (setup.defaultMemoryLimit ? "the default memory limit (" : "--max-memory (") +
              roughBytes(setup.maxMemoryBytes) + ")";
    else if (setup.timeLimitSeconds > 0 && seconds > kWarnMargin * setup.timeLimitSeconds)
      limit = "--time-limit " + roughDuration(setup.timeLimitSeconds);
    if (limit.empty()) return;
    warned = true;
    line.done();
    std::fprintf(stderr,
                 "%s%sthe search is estimated to need at least %s states, %s and %s at this "
                 "rate (from its first %zu of at most %zu layers); it will probably stop at %s "
                 "without an answer%s%s\n",
                 warningPrefix().c_str(), setup.prefix.c_str(), roughCount(states).c_str(),
                 roughBytes(bytes).c_str(), roughDuration(seconds).c_str(), p.layer,
                 setup.lastLayer, limit.c_str(), setup.instead.empty() ? "" : "; ",
                 setup.instead.c_str());
  }

  void operator()(const verifier::SearchProgress& p) {
    const double rate = p.seconds > 0 ? p.states / p.seconds : 0;
    const auto estimate = verifier::estimateTotalStates(p.layerStates, setup.lastLayer);
    if (estimate) warn(p, estimate->low, rate);
    const double all = estimate ? estimate->central : 0;  // 0: no estimate yet
    // The warning above quotes the low estimate ("at least"); where the best guess lies far
    // above it the line says both, so the two never seem to contradict each other.
    const double low = estimate ? estimate->low : 0;
    const bool wide = all > kWideEstimate * low;
    if (!line.due()) return;
    char head[160];
    std::snprintf(head, sizeof head, "%slayer %zu of at most %zu ", setup.prefix.c_str(), p.layer,
                  setup.lastLayer);
    std::string text = head;
    if (all > 0 && wide) {
      text += progressBar(p.states / all, 12) + " " + roughCount(p.states) + " of at least ~" +
              roughCount(low) + " states (maybe ~" + roughCount(all) + ")";
    } else if (all > 0) {
      text += progressBar(p.states / all, 12) + " " + roughCount(p.states) + " of ~" +
              roughCount(all) + " states";
    } else {
      text += progressBar(static_cast<double>(p.layer) / std::max<std::size_t>(setup.lastLayer, 1),
                          12) +
              " " + roughCount(p.states) + " states";
    }
    text += ", " + roughCount(rate) + "/s, " + roughBytes(p.memoryBytes);
    if (rate > 0 && wide && low > p.states)
      text += ", at least ~" + roughDuration((low - p.states) / rate) + " left";
    else if (rate > 0 && !wide && all > p.states)
      text += ", ~" + roughDuration((all - p.states) / rate) + " left";
    line.show(text);
  }
};

}  // namespace

std::string roughCount(double n) {
  char buf[32];
  if (!std::isfinite(n)) return "more than 1e308";
  if (n < 1e4)
    std::snprintf(buf, sizeof buf, "%.0f", n);
  else if (n < 1e6)
    std::snprintf(buf, sizeof buf, "%.0f k", n / 1e3);
  else if (n < 1e9)
    std::snprintf(buf, sizeof buf, "%.3g M", n / 1e6);
  else if (n < 1e12)
    std::snprintf(buf, sizeof buf, "%.3g G", n / 1e9);
  else
    std::snprintf(buf, sizeof buf, "%.1e", n);
  return buf;
}

std::string roughBytes(double bytes) {
  char buf[32];
  if (!std::isfinite(bytes)) return "more than 1e308 bytes";
  const char* units[] = {"B", "KB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1024 && u < 6) {
    bytes /= 1024;
    ++u;
  }
  if (bytes >= 1024) {
    std::snprintf(buf, sizeof buf, "%.1e EB", bytes);
    return buf;
  }
  std::snprintf(buf, sizeof buf, bytes < 10 ? "%.1f %s" : "%.0f %s", bytes, units[u]);
  return buf;
}

std::function<void(const verifier::SearchProgress&)> searchProgressLine(SearchProgressSetup setup) {
  auto state = std::make_shared<State>(std::move(setup));
  return [state](const verifier::SearchProgress& p) { (*state)(p); };
}

}  // namespace cairn::tools
