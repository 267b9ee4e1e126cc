#pragma once
// The shape library as the tests walk it: which files there are and what their headers promise
// (shapes/README.md: `; expect: valid`, `; algorithm: 1A`, ...). One reading of the headers, so
// that every test that sweeps "the valid designs" sweeps the same ones.

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "geometry/ShapeMap.h"
#include "geometry/ShapeParser.h"
#include "tests/CliRunner.h"

namespace cairn::test {

// The value of header comment `key:` of a shape file's text ("" when it has none), e.g.
// headerValue(text, "expect") == "valid".
inline std::string headerValue(const std::string& text, const std::string& key) {
  const std::string prefix = key + ":";
  for (const std::string& c : geometry::readShapeComments(text))
    if (c.rfind(prefix, 0) == 0) {
      std::string v = c.substr(prefix.size());
      v.erase(0, v.find_first_not_of(' '));
      return v;
    }
  return "";
}

// The .shape files below source folder `folder` (recursively, shapes/invalid-input excluded),
// sorted by path.
inline std::vector<std::string> shapeFiles(const std::string& folder) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(sourcePath(folder))) {
    if (!e.is_regular_file() || e.path().extension() != ".shape") continue;
    if (e.path().string().find("invalid-input") != std::string::npos) continue;
    out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

struct LibraryShape {
  std::string path;
  geometry::ShapeMap design;
};

// The designs below `folder` whose header says `expect: valid`, with at most `maxCells` cells.
inline std::vector<LibraryShape> validLibraryShapes(
    const std::string& folder = "shapes",
    std::size_t maxCells = std::numeric_limits<std::size_t>::max()) {
  std::vector<LibraryShape> out;
  for (const std::string& f : shapeFiles(folder)) {
    if (headerValue(slurp(f), "expect") != "valid") continue;
    geometry::ShapeMap design = geometry::readShapeFile(f);
    if (design.size() <= maxCells) out.push_back({f, std::move(design)});
  }
  return out;
}

}  // namespace cairn::test
