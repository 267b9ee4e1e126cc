#pragma once
// Rendering robot-level verification results (planner/RobotVerifier.h) as text and JSON.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "geometry/ShapeMap.h"
#include "planner/DistributedRobotSearch.h"
#include "planner/RobotVerifier.h"
#include "planner/Swarm.h"
#include "planner/SwarmView.h"

namespace cairn::reports {

// SPEC §5's robot-level verify document (without "file" and "cells", which the command adds).
// `instead`: for a run a budget stopped, the options that may finish it (robotAlternatives);
// written as `limit_detail.instead`.
nlohmann::json robotVerificationJson(const planner::RobotVerification& v,
                                     const planner::Swarm& swarm,
                                     const std::vector<std::string>& instead = {});

// One state of the swarm drawn as text; the legend is in robotVerificationText.
std::string drawRobotState(const geometry::ShapeMap& design, const planner::SwarmView& view,
                           const std::vector<geometry::Cell>& marked);

// The verdict, the counts and, for a counterexample, the interleaving and its last state drawn;
// after a budget's stop, a line naming the options in `instead`.
std::string robotVerificationText(const std::string& file, const geometry::ShapeMap& design,
                                  const planner::RobotVerification& v,
                                  const std::vector<std::string>& instead = {});

// What may finish a robot-level run that a budget (states, memory, time) stopped: the memory
// abstraction where the swarm's algorithm has one and it was not used, robot symmetry where it
// was not asked for. Empty for any other outcome.
std::vector<std::string> robotAlternatives(const planner::RobotVerification& v,
                                           const planner::Swarm& swarm, bool abstractMemory,
                                           bool symmetry);

// `verify --robots --mpi`'s `mpi` object: how the ranks shared the search
// (planner/DistributedRobotSearch.h).
nlohmann::json distributedRobotJson(const planner::RobotVerification& v,
                                    const planner::DistributedRobotStats& cost);

}  // namespace cairn::reports
