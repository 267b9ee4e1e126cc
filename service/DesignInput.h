#pragma once
// Reading the design a request names: the shape file (or standard input), its marker moved by
// --marker, and the cell limits of the engines that have one.

#include <cstddef>
#include <string>

#include "geometry/ShapeMap.h"

namespace cairn::service {

// readShapeFile, with the ShapeMap size limit reported as an InputError of that file; "-" reads
// standard input (named <stdin> in messages).
geometry::ShapeMap loadShape(const std::string& path);
// The name a design is shown under: the path, or "<stdin>" for "-".
inline std::string shownName(const std::string& path) { return path == "-" ? "<stdin>" : path; }

// `design` with its marker moved to the cell named by --marker "X,Y"; a malformed value or a
// cell outside the design is an InputError (of --marker, or of `file`).
geometry::ShapeMap relocateMarker(const std::string& file, const geometry::ShapeMap& design,
                                  const std::string& text);

// Requests with a cell limit check it right after parsing, before validating or searching, so
// that a design far too large is refused at once: an InputError of `file` naming `what` and the
// limit.
void checkCellLimit(const std::string& file, const geometry::ShapeMap& design, std::size_t limit,
                    const std::string& what);

}  // namespace cairn::service
