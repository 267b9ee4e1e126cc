#pragma once
// What tests compare JSON documents by: everything but the fields that measure time.

#include <string>

#include <nlohmann/json.hpp>

namespace cairn::test {

// The document with every field named *_seconds removed, at any depth.
inline nlohmann::json withoutSeconds(nlohmann::json j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& k = it.key();
      if (k.size() >= 8 && k.compare(k.size() - 8, 8, "_seconds") == 0) continue;
      out[k] = withoutSeconds(*it);
    }
    return out;
  }
  if (j.is_array())
    for (auto& e : j) e = withoutSeconds(e);
  return j;
}

}  // namespace cairn::test
