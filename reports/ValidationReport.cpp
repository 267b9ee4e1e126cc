#include "reports/ValidationReport.h"

#include <cstdio>
#include <sstream>
#include <unordered_map>

#include "reports/GridText.h"
#include "reports/JsonCells.h"

namespace cairn::reports {
namespace {

nlohmann::json problemsJson(const std::vector<geometry::Problem>& problems) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : problems) {
    nlohmann::json j = {{"kind", p.kind}, {"cells", cellsJson(p.cells)}, {"message", p.message}};
    if (p.kind == "narrow-concavity") j["narrowest_width"] = p.narrowestWidth;
    if (p.cellsTotal > p.cells.size()) j["cells_total"] = p.cellsTotal;
    a.push_back(std::move(j));
  }
  return a;
}

std::string formatWidth(double w) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", w);
  return buf;
}

}  // namespace

char problemLetter(std::size_t i) { return i < 26 ? static_cast<char>('a' + i) : '*'; }

nlohmann::json validationJson(const std::string& file, const geometry::ShapeMap& shape,
                              const geometry::ValidationReport& report) {
  return {{"file", file},
          {"name", shape.name()},
          {"valid", report.valid},
          {"cells", report.cells},
          {"robot_width", report.robotWidth},
          {"problems", problemsJson(report.problems)},
          {"warnings", problemsJson(report.warnings)},
          {"problem_counts", report.problemCounts},
          {"problems_total", report.problemTotal()}};
}

std::string validationText(const std::string& file, const geometry::ShapeMap& shape,
                           const geometry::ValidationReport& report) {
  std::ostringstream out;
  const geometry::Box& box = shape.bounds();
  out << file << ": " << (report.valid ? "valid" : "INVALID") << ", " << report.cells << " cells ("
      << box.width() << " x " << box.height() << "), robot width " << formatWidth(report.robotWidth)
      << " (clearance " << formatWidth(2 * report.robotWidth) << ")";
  const std::size_t total = report.problemTotal();
  if (total != 0) out << ", " << total << (total == 1 ? " problem" : " problems");
  if (!report.warnings.empty())
    out << ", " << report.warnings.size() << (report.warnings.size() == 1 ? " warning" : " warnings");
  out << "\n";

  // Problems are lettered a, b, c, ...; warnings continue the sequence.
  std::unordered_map<geometry::Cell, char, geometry::CellHash> marks;
  std::size_t letter = 0;
  for (const auto* list : {&report.problems, &report.warnings})
    for (const auto& p : *list) {
      for (auto c : p.cells) marks.emplace(c, problemLetter(letter));
      ++letter;
    }

  if (box.width() <= kMaxDrawnWidth && box.height() <= kMaxDrawnHeight && !box.empty()) {
    out << drawGrid(box, [&](geometry::Cell c) {
      if (auto it = marks.find(c); it != marks.end()) return it->second;
      if (c == geometry::Cell{0, 0} && shape.contains(c)) return 'M';
      return shape.contains(c) ? '#' : '.';
    });
    out << "  # design cell  M marker (0, 0)  . empty";
    if (!marks.empty()) out << "  a-z the cells of the problem with that letter";
    out << "\n";
  } else if (!box.empty()) {
    out << "  (the design is too large to draw here: " << box.width() << " x " << box.height()
        << "; use --json for every cell)\n";
  }
  letter = 0;
  for (const auto* list : {&report.problems, &report.warnings}) {
    if (list->empty()) continue;
    out << (list == &report.problems ? "problems:\n" : "warnings:\n");
    for (const auto& p : *list)
      out << "  " << problemLetter(letter++) << ") " << p.kind << ": " << p.message << "\n";
  }
  if (total > report.problems.size()) {
    out << "  ... " << total - report.problems.size() << " more not listed (";
    bool first = true;
    for (const auto& [kind, count] : report.problemCounts) {
      out << (first ? "" : ", ") << kind << " " << count;
      first = false;
    }
    out << " in all; --all-problems lists every one)\n";
  }
  return out.str();
}

}  // namespace cairn::reports
