#include "reports/RobotVerifyReport.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "planner/MemoryAbstraction.h"
#include "reports/GridText.h"
#include "reports/JsonCells.h"
#include "reports/Words.h"

namespace cairn::reports {


namespace {

// The average bytes of one stored state's encoding (planner/RobotVerifier.cpp, StoredSwarm),
// to two decimals.
double storedStateBytes(const planner::RobotVerification& v) {
  if (v.storedStates == 0) return 0;
  return std::round(100.0 * static_cast<double>(v.storedStateBytes) /
                    static_cast<double>(v.storedStates)) / 100.0;
}

}  // namespace

nlohmann::json robotVerificationJson(const planner::RobotVerification& v,
                                     const planner::Swarm& swarm,
                                     const std::vector<std::string>& instead) {
  nlohmann::json violations;
  for (std::size_t p = 0; p < planner::kRobotProperties; ++p)
    violations[std::string(planner::toString(static_cast<planner::RobotProperty>(p)))] = v.violations[p];
  nlohmann::json cx = nullptr, steps = nullptr;
  if (v.counterexample) {
    const auto& c = *v.counterexample;
    nlohmann::json robots = nlohmann::json::array();
    for (std::size_t r = 0; r < c.state.robots.size(); ++r) {
      const planner::RobotState& o = c.state.robots[r];
      nlohmann::json robot = {{"robot", r}, {"phase", std::string(planner::toString(o.phase))}};
      if (o.atStructure() || o.phase == planner::RobotPhase::Lost) {
        robot["site"] = cellJson({o.x, o.y});
        robot["heading"] = std::string(geometry::toString(o.heading));
      }
      robots.push_back(robot);
    }
    cx = {{"kind", std::string(planner::toString(c.kind))},
          {"trace", cellsJson(c.trace)},
          {"cells", cellsJson(c.cells)},
          {"structure", cellsJson(swarm.structure(c.state))},
          {"deadlock", c.deadlock},
          {"stuck", c.stuck},
          {"no_return_step",
           c.noReturnStep ? nlohmann::json(*c.noReturnStep) : nlohmann::json(nullptr)},
          {"step_count", c.steps.size()},
          {"robots", robots}};
    steps = c.steps;
  }
  nlohmann::json limit = nullptr, limitDetail = nullptr;
  if (v.limit != verifier::Limit::None) {
    limit = std::string(verifier::limitName(v.limit));
    limitDetail = {{"depth", v.depth}, {"states", v.states}};
    if (v.limit != verifier::Limit::Interrupted)
      limitDetail["option"] = "--" + std::string(verifier::toString(v.limit));
    // The abstraction could not decide: the exact search (without it) is the other answer.
    if (v.limit == verifier::Limit::Engine && v.abstraction) limitDetail["option"] = "--abstract-memory";
    // --robots any that could not decide: the exact search of a count K is the other answer.
    if (v.limit == verifier::Limit::Engine && v.anyRobots) limitDetail["option"] = "--robots";
    if (!instead.empty()) limitDetail["instead"] = instead;
  }
  nlohmann::json abstraction = nullptr;
  if (v.abstraction)
    abstraction = {{"shared_answers", v.abstraction->sharedAnswers},
                   {"unsafe_states", v.abstraction->unsafeStates},
                   {"undecided_states", v.abstraction->undecidedStates}};
  nlohmann::json symmetry = nullptr;
  if (v.symmetry) {
    const auto& r = *v.symmetry;
    symmetry = {{"applied", r.applied},
                {"reason", r.applied ? nlohmann::json(nullptr) : nlohmann::json(r.reason)}};
    if (r.applied) {
      const auto& c = r.stored;
      symmetry["states_stored"] = c.states;
      symmetry["transitions_stored"] = c.transitions;
      symmetry["complete_states_stored"] = c.completeStates;
      symmetry["deadlocks_stored"] = c.deadlocks;
      symmetry["stuck_stored"] = c.stuck;
      nlohmann::json stored = nlohmann::json::object();
      for (std::size_t i = 0; i < planner::kRobotProperties; ++i)
        stored[std::string(planner::toString(static_cast<planner::RobotProperty>(i)))] =
            c.violations[i];
      symmetry["violations_stored"] = stored;
    }
  }
  nlohmann::json any = nullptr, robots = v.robots, inCounterexample = nullptr;
  if (v.anyRobots) {
    const auto& a = *v.anyRobots;
    nlohmann::json replays = nlohmann::json::array();
    for (const auto& [k, verdict] : a.replays) replays.push_back({{"robots", k}, {"verdict", verdict}});
    any = {{"shared_states", a.sharedStates},
           {"local_states", a.localStates},
           {"largest_local_set", a.largestLocalSet},
           {"steps", a.steps},
           {"safety_proved", a.safetyProved},
           {"liveness_proved", a.livenessProved},
           {"fairness", a.fairness.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.fairness)},
           {"reason", a.reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.reason)},
           {"replays", replays}};
    robots = "any";
    if (a.robotsInCounterexample != 0) inCounterexample = a.robotsInCounterexample;
  }
  return {{"rules", v.rules},
          {"states", v.states},
          {"any_robots", any},
          {"robots_in_counterexample", inCounterexample},
          {"robot_symmetry", symmetry},
          {"memory_abstraction", abstraction},
          {"stored_state_bytes", storedStateBytes(v)},
          {"transitions", v.transitions},
          {"verdict", std::string(verifier::toString(v.verdict))},
          {"violations", violations},
          {"counterexample", cx},
          {"steps", steps},
          {"robots", robots},
          {"algorithm", v.algorithm},
          {"collisions", v.collisions},
          {"protocol", v.protocol.empty() ? nlohmann::json(nullptr) : nlohmann::json(v.protocol)},
          {"reduced", v.reduced},
          {"complete_states", v.completeStates},
          {"deadlocks", v.deadlocks},
          {"stuck", v.stuck},
          {"liveness_checked", v.livenessChecked},
          {"depth", v.depth},
          {"elapsed_seconds", v.seconds},
          {"limit", limit},
          {"limit_detail", limitDetail}};
}

// The state drawn: M marker, # block, X misplaced block, + empty design site, . outside; robots
// at the structure as their id (0-9, then a-z; * for several robots on one site), lower case x
// for the cells the violation names that are not blocks or robots.
std::string drawRobotState(const geometry::ShapeMap& design, const planner::SwarmView& view,
                           const std::vector<geometry::Cell>& marked) {
  std::map<geometry::Cell, char> glyphs;
  geometry::Box box = design.bounds();
  for (geometry::Cell c : marked) glyphs[c] = 'x';
  for (geometry::Cell c : view.blocks) {
    glyphs[c] = design.contains(c) ? '#' : 'X';
    box.include(c);
  }
  for (const planner::RobotMark& m : view.robots) {
    const char id = m.id < 10 ? static_cast<char>('0' + m.id)
                    : m.id < 36 ? static_cast<char>('a' + m.id - 10)
                                : '?';
    auto it = glyphs.find(m.site);
    const bool robotThere = it != glyphs.end() && it->second != 'x' && it->second != '#' &&
                            it->second != 'X';
    glyphs[m.site] = robotThere ? '*' : id;
    box.include(m.site);
  }
  return drawGrid(box, [&](geometry::Cell c) {
    if (c == geometry::Cell{0, 0}) return 'M';
    if (auto it = glyphs.find(c); it != glyphs.end()) return it->second;
    return design.contains(c) ? '+' : '.';
  });
}

std::vector<std::string> robotAlternatives(const planner::RobotVerification& v,
                                           const planner::Swarm& swarm, bool abstractMemory,
                                           bool symmetry) {
  const bool budget = v.limit == verifier::Limit::States || v.limit == verifier::Limit::Memory ||
                      v.limit == verifier::Limit::Time;
  if (v.verdict != verifier::Verdict::Incomplete || !budget) return {};
  std::vector<std::string> out;
  // The exact search multiplies the states by every robot's memory (label maps, walk counters);
  // the abstraction forgets it, which is what proves 1B beyond two robots.
  if (!abstractMemory && planner::memoryAbstractionObstacle(swarm).empty())
    out.push_back("--abstract-memory");
  if (!symmetry) out.push_back("--symmetry");
  return out;
}

std::string robotVerificationText(const std::string& file, const geometry::ShapeMap& design,
                                  const planner::RobotVerification& v,
                                  const std::vector<std::string>& instead) {
  std::ostringstream out;
  const planner::AnyRobotsAbstraction* any = v.anyRobots ? &*v.anyRobots : nullptr;
  out << v.rules << ", "
      << (any ? std::string("any number of robots") : plural(v.robots, "robot", "robots")) << " ("
      << v.collisions;
  if (!v.protocol.empty()) out << ", protocol " << v.protocol;
  out << ") on " << file << " (" << plural(design.size(), "cell", "cells") << "): ";
  switch (v.verdict) {
    case verifier::Verdict::Correct:
      if (any)
        out << "correct for any number of robots: no reachable state of any count has a "
               "misplaced block, a blocked site or a trapped site, and from every one the design "
               "can still be finished\n";
      else
        out << "correct: every interleaving can still finish the design from every reachable "
               "state, and no state has a misplaced block, a blocked site or a trapped site\n";
      break;
    case verifier::Verdict::Incomplete:
      out << "incomplete\n";
      break;
    case verifier::Verdict::Counterexample: {
      const auto& c = *v.counterexample;
      out << "counterexample, "
          << (c.kind != planner::RobotProperty::DeadEnd
                  ? "a " + std::string(planner::toString(c.kind)) + " state"
                  : c.deadlock ? std::string("a deadlock")
                  : c.stuck    ? std::string("a dead end where no block is attached any more")
                               : std::string("a dead end"))
          << " after " << plural(c.steps.size(), "step", "steps") << " ("
          << plural(c.trace.size(), "attachment", "attachments") << ")";
      if (any && any->robotsInCounterexample != 0)
        out << " with " << plural(any->robotsInCounterexample, "robot", "robots");
      out << "\n";
      break;
    }
  }
  out << "  " << plural(v.states, "state", "states") << ", "
      << plural(v.transitions, "transition", "transitions") << ", depth " << v.depth << ", "
      << plural(v.completeStates, "complete state", "complete states") << ", ";
  char secs[32];
  std::snprintf(secs, sizeof secs, "%.2f s", v.seconds);
  out << secs << "\n";
  char bytes[32];
  std::snprintf(bytes, sizeof bytes, "%.2f", storedStateBytes(v));
  if (!any)
    out << "  stored: " << plural(v.storedStates, "state", "states") << ", " << bytes
        << " bytes each\n";
  if (any) {
    out << "  any number of robots: " << plural(any->sharedStates, "shared state", "shared states")
        << " (structures with the blocks' state), " << plural(any->localStates, "abstract state", "abstract states")
        << " (the most local states of one shared state: " << any->largestLocalSet << "), "
        << plural(any->steps, "robot step", "robot steps") << " computed\n";
    if (any->safetyProved)
      out << "  safety proved for every number of robots"
          << (any->livenessProved ? "; the design can still be finished, under " + any->fairness
                                  : std::string())
          << "\n";
    if (!any->reason.empty()) out << "  " << any->reason << "\n";
    for (const auto& [k, verdict] : any->replays)
      out << "  exact search with " << plural(k, "robot", "robots") << ": " << verdict << "\n";
  }
  if (v.symmetry) {
    const auto& r = *v.symmetry;
    if (r.applied)
      out << "  robot symmetry: the robots are interchangeable; stored "
          << plural(r.stored.states, "state", "states") << " and "
          << plural(r.stored.transitions, "transition", "transitions")
          << ", one per permutation class, standing for the " << v.states << " and "
          << v.transitions << " above\n";
    else
      out << "  robot symmetry: not applied (" << r.reason << ")\n";
  }
  if (v.abstraction) {
    const auto& a = *v.abstraction;
    out << "  memory abstracted: the counts are of abstract states (robot memory forgotten), "
        << plural(a.sharedAnswers, "set", "sets")
        << " of answers to questions that several robots' steps share; ";
    if (!v.livenessChecked)
      out << "not decided\n";
    else if (a.unsafeStates + a.undecidedStates == 0)
      out << "from every abstract state the robots can be scheduled to finish, whatever the "
             "answers, and none is unsafe: a proof for the real robots\n";
    else
      out << plural(a.unsafeStates, "abstract state is", "abstract states are") << " unsafe and "
          << a.undecidedStates
          << " cannot be scheduled to finish for every answer: the abstraction forgets what "
             "decides them (run without --abstract-memory for the exact search)\n";
  }
  if (v.violations[0] + v.violations[1] + v.violations[2] + v.violations[3] != 0)
    out << "  violating states: dead end " << v.violations[0] << " (deadlocks " << v.deadlocks
        << ", stuck " << v.stuck << "), blocked " << v.violations[1] << ", trapped " << v.violations[2] << ", misplaced "
        << v.violations[3] << "\n";
  if (v.limit != verifier::Limit::None)
    out << "  stopped by " << verifier::limitPhrase(v.limit) << " at depth " << v.depth << " after "
        << plural(v.states, "state", "states")
        << (v.livenessChecked ? "" : "; liveness (dead ends other than deadlocks) not checked")
        << "\n";
  if (!instead.empty()) {
    out << "  the exact search may not finish this design: try";
    for (const std::string& option : instead) {
      out << " " << option;
      if (option == "--abstract-memory")
        out << " (forgets robot memory; an adversary answers what it would decide)";
      else if (option == "--symmetry")
        out << " (one state per permutation of interchangeable robots)";
      if (&option != &instead.back()) out << ",";
    }
    out << "\n";
  }
  if (!v.counterexample) return out.str();
  const auto& c = *v.counterexample;
  out << "shortest interleaving:\n";
  if (c.steps.empty()) out << "  (none: the initial state)\n";
  for (std::size_t i = 0; i < c.steps.size(); ++i) out << "  " << (i + 1) << ". " << c.steps[i] << "\n";
  out << "attachments in order:";
  for (geometry::Cell a : c.trace) out << " " << geometry::toString(a);
  out << (c.trace.empty() ? " none\n" : "\n");
  out << "state after the interleaving:\n"
      << drawRobotState(design, c.view, c.cells)
      << "  M marker  # block  X misplaced block  + empty design site  . outside the design\n"
         "  0-9 robot at the structure (* several)  x the cells the violation names\n";
  for (const planner::RobotMark& m : c.view.robots)
    out << "  robot " << m.id << " at " << geometry::toString(m.site) << " facing "
        << geometry::toString(m.heading) << (m.lost ? " (lost)" : "") << "\n";
  switch (c.kind) {
    case planner::RobotProperty::Misplaced:
      out << "a block lies outside the design:";
      break;
    case planner::RobotProperty::Blocked:
      out << "blocked site: the first cell has blocks on the two opposite sides that follow, so "
             "it can never be filled:";
      break;
    case planner::RobotProperty::Trapped:
      out << "trapped: no robot can reach these empty design sites from outside:";
      break;
    case planner::RobotProperty::DeadEnd:
      out << (c.deadlock ? "deadlock: no robot can act, and these design sites are still empty:"
              : c.stuck  ? "dead end: robots can still act, but none will ever attach another "
                           "block; still empty:"
                         : "dead end: robots can still act, but no interleaving from here "
                           "finishes the design; still empty:");
      break;
  }
  for (geometry::Cell a : c.cells) out << " " << geometry::toString(a);
  out << "\n";
  if (c.noReturnStep)
    out << (*c.noReturnStep == 0
                ? std::string("no interleaving finishes the design, even from the start")
                : "the design could still be finished before step " +
                      std::to_string(*c.noReturnStep) + ", not after it")
        << "\n";
  return out.str();
}

nlohmann::json distributedRobotJson(const planner::RobotVerification& v,
                                    const planner::DistributedRobotStats& cost) {
  return {{"ranks", cost.ranks},
          {"bytes_sent", cost.bytesSent},
          {"bytes_sent_per_state", v.storedStates ? static_cast<double>(cost.bytesSent) /
                                                        static_cast<double>(v.storedStates)
                                                  : 0.0},
          {"exchange_rounds", cost.rounds},
          {"liveness_rounds", cost.livenessRounds},
          {"layer_seconds", cost.layerSeconds}};
}

}  // namespace cairn::reports
