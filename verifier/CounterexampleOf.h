#pragma once
// The counterexample at the end of a shortest path of a structure model, worded the same way by
// every explicit search (the explorer and the sweep's light driver): the trace of attached cells,
// the final structure and its violations with the path's own kind first.

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/ShapeMap.h"
#include "verifier/DesignMasks.h"
#include "verifier/Property.h"
#include "verifier/RuleSet.h"
#include "verifier/Explorer.h"
#include "verifier/Violation.h"

namespace cairn::verifier {

// `path` runs from the initial state to a state showing `violations` (a Property mask); each
// step adds one design cell. Throws std::logic_error when the last state does not show them:
// the search and the properties disagree, which is a bug of cairn.
template <class Model>
Counterexample counterexampleOf(const geometry::ShapeMap& design, const DesignMasks& masks,
                                const RuleSet& rules, const Model& model,
                                const std::vector<typename Model::Key>& path,
                                std::uint8_t violations) {
  Counterexample cx;
  cx.kind = primaryViolation(violations);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const auto before = model.structure(path[i - 1]), after = model.structure(path[i]);
    cx.trace.push_back(design.cells()[andNot(after, before).first()]);
  }
  const auto& last = path.back();
  cx.structure = cellsOf(design, model.view(last));
  std::vector<Word> attachable(masks.words());
  rules.attachable(model.view(last), model.protocol(last), CellSetRef{attachable});
  const bool any = std::any_of(attachable.begin(), attachable.end(), [](Word w) { return w; });
  cx.violations = violationsOf(design, masks, model.view(last), any);
  std::stable_partition(cx.violations.begin(), cx.violations.end(),
                        [&](const Violation& x) { return x.kind == cx.kind; });
  if (cx.violations.empty() || cx.violations.front().kind != cx.kind)
    throw std::logic_error("cairn internal error: counterexample state does not violate " +
                           std::string(toString(cx.kind)));
  return cx;
}

}  // namespace cairn::verifier
