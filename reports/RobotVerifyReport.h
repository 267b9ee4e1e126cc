#pragma once
// Rendering robot-level verification results (planner/RobotVerifier.h) as text and JSON.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "geometry/ShapeMap.h"
#include "planner/RobotVerifier.h"
#include "planner/Swarm.h"
#include "planner/SwarmView.h"

namespace cairn::reports {

// SPEC §5's robot-level verify document (without "file" and "cells", which the command adds).
nlohmann::json robotVerificationJson(const planner::RobotVerification& v,
                                     const planner::Swarm& swarm);

// One state of the swarm drawn as text; the legend is in robotVerificationText.
std::string drawRobotState(const geometry::ShapeMap& design, const planner::SwarmView& view,
                           const std::vector<geometry::Cell>& marked);

// The verdict, the counts and, for a counterexample, the interleaving and its last state drawn.
std::string robotVerificationText(const std::string& file, const geometry::ShapeMap& design,
                                  const planner::RobotVerification& v);

}  // namespace cairn::reports
