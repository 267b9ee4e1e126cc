#pragma once
// Small pieces every subcommand uses: loading a shape file, printing the one JSON document.

#include <nlohmann/json.hpp>
#include <string>

#include "geometry/ShapeMap.h"

namespace cairn::tools {

// readShapeFile, with the ShapeMap size limit reported as an InputError of that file.
geometry::ShapeMap loadShape(const std::string& path);

// Writes `text` to a temporary file beside `path` and renames it into place, so no reader ever
// sees a half-written file. Throws InputError when it cannot.
void writeFileAtomically(const std::string& path, const std::string& text);

// Prints `doc` as the single JSON document on stdout (SPEC §4: nothing else goes there).
void printJson(const nlohmann::json& doc);

}  // namespace cairn::tools
