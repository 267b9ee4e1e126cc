#include "service/CheckpointFingerprint.h"

#include <cstdint>
#include <cstdio>

namespace cairn::service {

std::string checkpointFingerprint(const geometry::ShapeMap& design, const std::string& rules,
                                  const std::string& variant, bool exploreAll) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&](std::int64_t v) {
    for (int i = 0; i < 8; ++i)
      h = (h ^ static_cast<std::uint8_t>(v >> (8 * i))) * 0x100000001b3ull;
  };
  for (const geometry::Cell& c : design.cells()) {
    mix(c.x);
    mix(c.y);
  }
  mix(design.markerEdge() ? static_cast<std::int64_t>(*design.markerEdge()) + 1 : 0);
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(h));
  return std::string("cairn=") + CAIRN_VERSION + "\ndesign=" + std::to_string(design.size()) +
         " cells, hash " + hash + "\nrules=" + rules +
         "\nvariant=" + (variant.empty() ? "none" : variant) +
         "\nexplore-all=" + (exploreAll ? "yes" : "no");
}

}  // namespace cairn::service
