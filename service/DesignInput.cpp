#include "service/DesignInput.h"

#include <stdexcept>

#include "geometry/InputError.h"
#include "geometry/ShapeParser.h"
#include "service/BlockingIo.h"
#include "verifier/Replay.h"

namespace cairn::service {

geometry::ShapeMap loadShape(const std::string& path) {
  try {
    if (path == "-") {
      // Standard input, read once and bounded like a file; waited for interruptibly.
      return geometry::parseShape(readWholeFile("-", "the design", geometry::kMaxShapeFileBytes),
                                  "<stdin>");
    }
    return geometry::readShapeFile(path);
  } catch (const std::length_error& e) {
    throw InputError(path, 0, 0, e.what());
  }
}

void checkCellLimit(const std::string& file, const geometry::ShapeMap& design, std::size_t limit,
                    const std::string& what) {
  if (design.size() <= limit) return;
  throw InputError(file, 0, 0,
                   "the design has " + std::to_string(design.size()) + " cells; " + what +
                       " takes at most " + std::to_string(limit));
}

geometry::ShapeMap relocateMarker(const std::string& file, const geometry::ShapeMap& design,
                                  const std::string& text) {
  const auto cell = verifier::parseCell(text);
  if (!cell) throw InputError("--marker", 0, 0, "expected X,Y (two integers), not '" + text + "'");
  if (!design.contains(*cell))
    throw InputError(file, 0, 0,
                     "--marker " + geometry::toString(*cell) + " is not a cell of the design");
  return design.withMarkerAt(*cell);
}

}  // namespace cairn::service
