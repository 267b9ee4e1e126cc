#include "tools/CommandSupport.h"

#include <iostream>
#include <stdexcept>

#include "geometry/InputError.h"
#include "geometry/ShapeParser.h"

namespace cairn::tools {

geometry::ShapeMap loadShape(const std::string& path) {
  try {
    return geometry::readShapeFile(path);
  } catch (const std::length_error& e) {
    throw InputError(path, 0, 0, e.what());
  }
}

void printJson(const nlohmann::json& doc) { std::cout << doc.dump(2) << "\n" << std::flush; }

}  // namespace cairn::tools
