#pragma once
// What every per-design JSON document carries besides its own fields (SPEC §4), added by
// whoever asked for it: the CLI's answer and the Python module's to_dict().

#include <nlohmann/json.hpp>
#include <string>

namespace cairn::reports {

// "file": the design as it was named, "cells": its number of cells.
inline void addDesignFields(nlohmann::json& doc, const std::string& file, std::size_t cells) {
  doc["file"] = file;
  doc["cells"] = cells;
}

}  // namespace cairn::reports
