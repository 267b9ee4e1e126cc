#include "tools/CommandSupport.h"

#include <sys/resource.h>

#include <algorithm>
#include <iostream>

#include "geometry/Validation.h"
#include "reports/Document.h"
#include "tools/Terminal.h"

namespace cairn::tools {

void warnIfInvalid(const std::string& file, const geometry::ShapeMap& design, const char* doing,
                   std::optional<geometry::Algorithm> algorithm, std::optional<double> robotWidth) {
  geometry::ValidationOptions options;
  options.algorithm = algorithm;
  options.robotWidth = robotWidth;
  const geometry::ValidationReport report = geometry::validate(design, options);
  // Validation's warnings (an interior marker for 1B: robots may get lost) matter to the run as
  // much as its problems do, so they are repeated here.
  for (const geometry::Problem& w : report.warnings)
    std::cerr << warningPrefix() << file << ": " << w.message << " (" << w.kind << ")\n";
  if (report.valid) return;
  std::cerr << warningPrefix() << file << " is not a valid design";
  if (robotWidth) std::cerr << " for a robot " << *robotWidth << " blocks wide";
  std::cerr << " (";
  bool first = true;
  for (const auto& [kind, count] : report.problemCounts) {
    std::cerr << (first ? "" : ", ") << kind;
    if (count > 1) std::cerr << " x" << count;
    first = false;
  }
  std::cerr << "; see `cairn validate" << (robotWidth ? " --robot`" : "`") << "); " << doing
            << " it anyway\n";
}

namespace {

// Arrays of numbers and of [x, y] pairs stay on one line; everything else is indented, so a
// design's cells read as a list of coordinates instead of a column of digits.
bool isFlat(const nlohmann::json& j) {
  if (!j.is_array()) return !j.is_object();
  for (const auto& e : j)
    if (e.is_object() || (e.is_array() && !std::all_of(e.begin(), e.end(), [](const auto& x) {
                            return x.is_primitive();
                          })))
      return false;
  return true;
}

void write(std::ostream& out, const nlohmann::json& j, int indent) {
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  if (isFlat(j)) {
    out << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    return;
  }
  const bool object = j.is_object();
  out << (object ? "{" : "[");
  if (j.empty()) {
    out << (object ? "}" : "]");
    return;
  }
  out << "\n";
  bool first = true;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!first) out << ",\n";
    first = false;
    out << pad;
    if (object) out << nlohmann::json(it.key()).dump() << ": ";
    write(out, *it, indent + 2);
  }
  out << "\n" << std::string(static_cast<std::size_t>(indent), ' ') << (object ? "}" : "]");
}

}  // namespace

void printJson(const nlohmann::json& doc) {
  write(std::cout, doc, 0);
  std::cout << "\n" << std::flush;
}

std::uint64_t peakRssBytes() {
  struct rusage ru {};
  ::getrusage(RUSAGE_SELF, &ru);
  return static_cast<std::uint64_t>(ru.ru_maxrss) * 1024;
}

void emit(const Answer& answer, const std::function<nlohmann::json()>& document,
          const std::function<std::string()>& text) {
  if (!answer.json) {
    printText(text());
    return;
  }
  eraseProgress();
  nlohmann::json doc = document();
  if (!answer.file.empty()) reports::addDesignFields(doc, answer.file, answer.cells);
  if (answer.resources) {
    if (!doc.contains("resources")) doc["resources"] = nlohmann::json::object();
    doc["resources"]["peak_rss_bytes"] = peakRssBytes();
  }
  printJson(doc);
}

}  // namespace cairn::tools
