#include "planner/AnyRobotsSearch.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <functional>
#include <iterator>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "planner/RobotAlgorithms.h"
#include "planner/RobotSearchParts.h"
#include "planner/protocols/RobotProtocol.h"
#include "verifier/DesignMasks.h"
#include "verifier/MemoryBudget.h"
#include "verifier/search/MemoryMargin.h"

namespace cairn::planner {

using detail::SafetyCheck;
using geometry::Cell;

namespace {

// The algorithms and collision rules the liveness argument of docs/robots-any.md covers: the
// paper's memoryless algorithms, robots sharing sites. Empty when it applies, else why not.
std::string livenessObstacle(const Swarm& swarm) {
  if (!swarm.algorithmInfo().livenessArgued) {
    std::vector<std::string> argued;
    for (const RobotAlgorithmInfo& a : robotAlgorithms())
      if (a.livenessArgued) argued.push_back(a.name);
    std::string list;  // "1A, 1C and 2"
    for (std::size_t i = 0; i < argued.size(); ++i)
      list += (i == 0 ? "" : i + 1 == argued.size() ? " and " : ", ") + argued[i];
    return "that the design can still be finished is argued for the paper's algorithms " + list +
           " only, not for " + swarm.algorithmInfo().name;
  }
  if (!swarm.options().collisions.shareSites)
    return "that the design can still be finished is argued for share-sites collisions only: "
           "under wait a robot can be kept waiting behind others";
  return {};
}

// The world without its robots, as bytes: equal bytes, equal shared state.
std::string sharedKey(const Swarm::State& s) {
  std::string key;
  key.append(reinterpret_cast<const char*>(s.structure.data()),
             s.structure.size() * sizeof(verifier::Word));
  for (Cell c : s.misplaced) {
    key.append(reinterpret_cast<const char*>(&c.x), sizeof c.x);
    key.append(reinterpret_cast<const char*>(&c.y), sizeof c.y);
  }
  key.push_back('|');
  key.append(reinterpret_cast<const char*>(s.faces.data()), s.faces.size());
  return key;
}

bool sameShared(const Swarm::State& a, const Swarm::State& b) {
  return a.structure == b.structure && a.misplaced == b.misplaced && a.faces == b.faces;
}

// A robot's local state as bytes (every field: states differ exactly when their bytes do).
std::string localKey(const RobotState& r) {
  char b[16];
  b[0] = static_cast<char>(r.phase);
  b[1] = static_cast<char>(static_cast<int>(r.heading) | r.flags << 2);
  std::memcpy(b + 2, &r.x, 2);
  std::memcpy(b + 4, &r.y, 2);
  std::memcpy(b + 6, &r.dx, 2);
  std::memcpy(b + 8, &r.dy, 2);
  std::memcpy(b + 10, &r.counter, 4);
  return std::string(b, 14);
}

Cell siteOf(const RobotState& r) { return {r.x, r.y}; }

struct SharedState {
  Swarm::State world;  // two robots' slots, overwritten per context
  std::uint32_t parent = 0;
  Cell attached{0, 0};  // the block that made it from its parent's world
  std::vector<RobotState> locals;
  std::unordered_set<std::string> keys;
  bool addLocal(const RobotState& r) {
    if (!r.atStructure() && r.phase != RobotPhase::Away) return false;  // lost, removed
    if (!keys.insert(localKey(r)).second) return false;
    locals.push_back(r);
    return true;
  }
};

// What an attachment from one shared state carries into the next: the site (robots there back
// off) and the two robots' states after the step.
struct Attachment {
  Swarm::State world;
  Cell site{0, 0};
  std::vector<RobotState> carried;
};

class Abstraction {
 public:
  Abstraction(const Swarm& pair, const AnyRobotsOptions& options)
      : pair_(pair), protocol_(pair.protocol()), masks_(pair.design()), options_(options) {}

  enum class Outcome { Proved, Unsafe, NotLive, Broken, Limit };

  Outcome run(AnyRobotsAbstraction& a, bool checkLiveness) {
    const auto start = std::chrono::steady_clock::now();
    elapsed_ = [start] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    Swarm::State s0 = pair_.initial();
    pair_.canonicalize(s0);
    layers_.assign(pair_.design().size() + 2, {});
    create(s0, 0, {0, 0});
    states_[0].addLocal(RobotState{RobotPhase::Away});
    if (SafetyCheck{masks_}(s0) != 0) {
      found_ = 0;
      return Outcome::Unsafe;
    }
    for (std::size_t layer = 0; layer < layers_.size(); ++layer) {
      for (std::size_t k = 0; k < layers_[layer].size(); ++k) {
        const std::uint32_t g = layers_[layer][k];
        if (const verifier::Limit l = limitNow(); l != verifier::Limit::None) {
          limit_ = l;
          return Outcome::Limit;
        }
        depth_ = layer;
        std::map<std::string, Attachment> out;
        if (!pair_.complete(states_[g].world)) {
          if (!close(g, out)) return Outcome::Broken;
          if (checkLiveness && !notLive_ && !solo(g)) notLive_ = g;
        } else {
          ++complete_;
        }
        SharedState& here = states_[g];
        a.localStates += here.locals.size();
        a.largestLocalSet = std::max<std::uint64_t>(a.largestLocalSet, here.locals.size());
        for (auto& [key, at] : out) {
          auto [it, isNew] = index_.try_emplace(key, static_cast<std::uint32_t>(states_.size()));
          if (isNew) {
            create(at.world, g, at.site);
            if (SafetyCheck{masks_}(at.world) != 0) {
              found_ = it->second;
              return Outcome::Unsafe;
            }
          }
          SharedState& next = states_[it->second];
          next.addLocal(RobotState{RobotPhase::Away});
          for (const RobotState& r : states_[g].locals)
            if (!(r.atStructure() && siteOf(r) == at.site)) next.addLocal(r);
          for (const RobotState& r : at.carried) next.addLocal(r);
        }
        // Its local states are no longer needed: only its place on the abstract path is.
        SharedState& done = states_[g];
        std::vector<RobotState>().swap(done.locals);
        std::unordered_set<std::string>().swap(done.keys);
      }
    }
    return notLive_ ? Outcome::NotLive : Outcome::Proved;
  }

  std::uint64_t sharedStates() const { return states_.size(); }
  std::uint64_t steps() const { return steps_; }
  std::uint64_t complete() const { return complete_; }
  std::size_t depth() const { return depth_; }
  verifier::Limit limit() const { return limit_; }
  double seconds() const { return elapsed_ ? elapsed_() : 0.0; }
  const std::string& broken() const { return broken_; }
  std::optional<std::uint32_t> found() const { return found_; }
  std::optional<std::uint32_t> notLive() const { return notLive_; }
  const std::string& notLiveRobot() const { return notLiveRobot_; }
  std::uint64_t peakBytes() const { return peakBytes_; }

  // The attachments that lead to shared state g, from the marker.
  std::vector<Cell> pathTo(std::uint32_t g) const {
    std::vector<Cell> path;
    for (; g != 0; g = states_[g].parent) path.push_back(states_[g].attached);
    std::reverse(path.begin(), path.end());
    return path;
  }
  const Swarm::State& world(std::uint32_t g) const { return states_[g].world; }

 private:
  void create(const Swarm::State& world, std::uint32_t parent, Cell site) {
    SharedState s;
    s.world = world;
    s.world.robots.assign(2, RobotState{RobotPhase::Away});
    s.parent = parent;
    s.attached = site;
    const std::uint32_t id = static_cast<std::uint32_t>(states_.size());
    if (id == 0) index_.emplace(sharedKey(world), 0);
    states_.push_back(std::move(s));
    layers_[std::min(layers_.size() - 1, pair_.blocks(world))].push_back(id);
  }

  verifier::Limit limitNow() {
    const double now = elapsed_();
    if (const verifier::Limit l = options_.clock(now); l != verifier::Limit::None) return l;
    if (options_.maxStates > 0 && states_.size() > options_.maxStates)
      return verifier::Limit::States;
    peakBytes_ = std::max(peakBytes_, verifier::residentBytes());
    if (options_.maxMemoryBytes > 0 &&
        verifier::search::nearMemoryLimit(options_.maxMemoryBytes))
      return verifier::Limit::Memory;
    return verifier::Limit::None;
  }

  // Every robot step from shared state g, beside every companion it may read; new local states
  // are added to g's set until none is new. Attachments go to `out` by the next world's key.
  // False when a step breaks the contract the abstraction rests on (`broken_` says how).
  bool close(std::uint32_t g, std::map<std::string, Attachment>& out) {
    SharedState& here = states_[g];
    Swarm::State ctx = here.world;
    std::vector<Swarm::Successor> next;
    for (std::size_t i = 0; i < here.locals.size(); ++i) {
      for (std::size_t j = 0; j <= i; ++j) {
        for (int order = 0; order < (i == j ? 1 : 2); ++order) {
          ctx.robots[0] = here.locals[order == 0 ? i : j];
          ctx.robots[1] = here.locals[order == 0 ? j : i];
          for (std::size_t r = 0; r < 2; ++r) {
            const RobotState& me = ctx.robots[r];
            const RobotState& other = ctx.robots[1 - r];
            // An arrival reads the others only to refuse poses: taken alone it has them all.
            if (me.phase == RobotPhase::Away && other.phase != RobotPhase::Away) continue;
            if (me.phase != RobotPhase::Away && other.phase != RobotPhase::Away &&
                !protocol_.mayReadRobot(ctx, r, 1 - r))
              continue;  // the same steps as beside no companion
            next.clear();
            pair_.successors(ctx, r, next, false);
            ++steps_;
            for (Swarm::Successor& t : next)
              if (!take(g, ctx, r, t.state, out)) return false;
          }
        }
      }
      if ((i & 63) == 63 && limitNow() != verifier::Limit::None) break;  // run() stops
    }
    return true;
  }

  bool take(std::uint32_t g, const Swarm::State& before, std::size_t r, Swarm::State after,
            std::map<std::string, Attachment>& out) {
    pair_.canonicalize(after);
    const std::size_t q = 1 - r;
    SharedState& here = states_[g];
    if (sameShared(before, after)) {
      if (!(after.robots[q] == before.robots[q])) {
        broken_ = "a step of one robot changed another robot's state without attaching";
        return false;
      }
      here.addLocal(after.robots[r]);
      return true;
    }
    if (pair_.blocks(after) != pair_.blocks(before) + 1) {
      broken_ = "a step changed the blocks' state without attaching exactly one block";
      return false;
    }
    const std::vector<Cell> had = pair_.structure(before), now = pair_.structure(after);
    std::vector<Cell> added;
    std::set_difference(now.begin(), now.end(), had.begin(), had.end(), std::back_inserter(added),
                        geometry::rowMajorLess);
    const Cell site = added.front();
    const RobotState& o = before.robots[q];
    const bool displaced =
        o.atStructure() && siteOf(o) == site && after.robots[q] == RobotState{RobotPhase::Away};
    if (!(after.robots[q] == o) && !displaced) {
      broken_ =
          "an attachment changed another robot's state other than by sending it from the "
          "attached site";
      return false;
    }
    Attachment& at = out[sharedKey(after)];
    if (at.carried.empty()) {
      at.world = after;
      at.site = site;
    }
    at.carried.push_back(after.robots[r]);
    at.carried.push_back(after.robots[q]);
    return true;
  }

  // Whether from every local state at the structure of g a robot alone attaches a block
  // within finitely many steps.
  bool solo(std::uint32_t g) {
    const SharedState& here = states_[g];
    Swarm::State ctx = here.world;
    ctx.robots[1] = RobotState{RobotPhase::Away};
    std::unordered_map<std::string, bool> attaches;
    std::vector<std::string> path;
    std::unordered_set<std::string> onPath;
    std::vector<Swarm::Successor> next;
    for (const RobotState& start : here.locals) {
      if (!start.atStructure()) continue;
      path.clear();
      onPath.clear();
      RobotState cur = start;
      bool result = false;
      for (;;) {
        std::string key = localKey(cur);
        if (auto it = attaches.find(key); it != attaches.end()) {
          result = it->second;
          break;
        }
        if (!onPath.insert(key).second) break;  // walks round for good
        path.push_back(std::move(key));
        ctx.robots[0] = cur;
        next.clear();
        pair_.successors(ctx, 0, next, false);
        if (next.size() != 1) break;  // cannot act alone (or a choice: not this argument's)
        Swarm::State& after = next.front().state;
        if (!sameShared(ctx, after)) {
          result = true;
          break;
        }
        pair_.canonicalize(after);
        cur = after.robots[0];
      }
      for (const std::string& k : path) attaches[k] = result;
      if (!result) {
        notLiveRobot_ =
            std::string(toString(start.phase)) + " at " + geometry::toString(start.pose());
        return false;
      }
    }
    return true;
  }

  const Swarm& pair_;
  const RobotProtocol& protocol_;
  verifier::DesignMasks masks_;
  const AnyRobotsOptions& options_;
  std::function<double()> elapsed_;
  std::vector<SharedState> states_;
  std::unordered_map<std::string, std::uint32_t> index_;
  std::vector<std::vector<std::uint32_t>> layers_;
  std::uint64_t steps_ = 0, complete_ = 0, peakBytes_ = 0;
  std::size_t depth_ = 0;
  verifier::Limit limit_ = verifier::Limit::None;
  std::string broken_, notLiveRobot_;
  std::optional<std::uint32_t> found_, notLive_;
};

std::string cellsText(const std::vector<Cell>& cells) {
  if (cells.empty()) return "none";
  std::string text;
  for (Cell c : cells) text += (text.empty() ? "" : ", ") + geometry::toString(c);
  return text;
}

std::string propertiesText(SafetyMask m) {
  std::string text;
  for (RobotProperty p : {RobotProperty::Misplaced, RobotProperty::Blocked, RobotProperty::Trapped})
    if (m & detail::bitOf(p))
      text += (text.empty() ? "" : ", ") +
              std::string(p == RobotProperty::Misplaced ? "a misplaced block"
                          : p == RobotProperty::Blocked ? "a blocked site"
                                                        : "a trapped site");
  return text;
}

}  // namespace

std::string anyRobotsObstacle(const Swarm& swarm) {
  if (!swarm.initial().labels.empty())
    return "algorithm " + swarm.algorithmInfo().name +
           "'s robots remember labels from one step to the next; the abstraction for any number "
           "of robots keeps a robot's local state exactly and covers memoryless robots only";
  return {};
}

RobotVerification verifyAnyRobots(const geometry::ShapeMap& design,
                                  const RobotAlgorithmInfo& algorithm, const SwarmOptions& options,
                                  const AnyRobotsOptions& search) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const Swarm pair(design, algorithm, 2, options);
  RobotVerification v;
  v.rules = robotRulesName(pair);
  v.algorithm = algorithm.name;
  v.collisions = toString(options.collisions);
  v.protocol = pair.protocolName();
  v.reduced = true;
  v.threads = 1;
  AnyRobotsAbstraction a;
  const std::string liveness = livenessObstacle(pair);
  a.fairness = liveness.empty()
                   ? "a free scheduler, as for --robots K: from every reachable state some "
                     "schedule finishes the design (share-sites: the lowest-id robot at the "
                     "structure attaches next, robots passing its site moved aside; "
                     "docs/robots-any.md)"
                   : "";
  if (const std::string why = anyRobotsObstacle(pair); !why.empty()) {
    a.reason = why;
    v.verdict = verifier::Verdict::Incomplete;
    v.limit = verifier::Limit::Engine;
    v.anyRobots = a;
    v.seconds = elapsed();
    return v;
  }
  if (design.size() > verifier::kMaxVerifierCells)
    throw std::length_error("the design has more than " +
                            std::to_string(verifier::kMaxVerifierCells) + " cells");

  Abstraction abs(pair, search);
  const Abstraction::Outcome outcome = abs.run(a, liveness.empty());
  a.sharedStates = abs.sharedStates();
  a.steps = abs.steps();
  v.states = a.localStates;
  v.transitions = a.steps;
  v.completeStates = abs.complete();
  v.storedStates = a.localStates;
  v.depth = abs.depth();
  v.peakMemoryBytes = abs.peakBytes();

  const auto finish = [&](verifier::Verdict verdict, verifier::Limit limit) {
    v.verdict = verdict;
    v.limit = limit;
    v.anyRobots = a;
    v.seconds = elapsed();
    return v;
  };
  switch (outcome) {
    case Abstraction::Outcome::Limit:
      return finish(verifier::Verdict::Incomplete, abs.limit());
    case Abstraction::Outcome::Broken:
      a.reason = "the abstraction does not apply to this algorithm: " + abs.broken();
      return finish(verifier::Verdict::Incomplete, verifier::Limit::Engine);
    case Abstraction::Outcome::Proved:
      a.safetyProved = true;
      if (!liveness.empty()) {
        a.reason =
            "no reachable state has a misplaced block, a blocked or a trapped site, for "
            "every number of robots; " +
            liveness;
        return finish(verifier::Verdict::Incomplete, verifier::Limit::Engine);
      }
      a.livenessProved = true;
      v.livenessChecked = true;
      return finish(verifier::Verdict::Correct, verifier::Limit::None);
    case Abstraction::Outcome::Unsafe:
    case Abstraction::Outcome::NotLive:
      break;
  }

  // What the abstraction found, replayed by the exact search of a concrete count.
  std::string found;
  if (outcome == Abstraction::Outcome::Unsafe) {
    const std::uint32_t g = *abs.found();
    found = "the abstraction reaches " +
            propertiesText(SafetyCheck{verifier::DesignMasks(design)}(abs.world(g))) +
            " after attaching " + cellsText(abs.pathTo(g));
  } else {
    a.safetyProved = true;
    const std::uint32_t g = *abs.notLive();
    found =
        "no reachable state has a misplaced block, a blocked or a trapped site, for every "
        "number of robots; but a robot " +
        abs.notLiveRobot() + " on the structure after attaching " + cellsText(abs.pathTo(g)) +
        " never attaches when alone";
  }
  for (std::size_t k = 1; k <= search.replayRobots; ++k) {
    InterleavingOptions exact = search;
    if (search.timeLimitSeconds > 0) {
      exact.timeLimitSeconds = search.timeLimitSeconds - elapsed();
      if (exact.timeLimitSeconds <= 0) break;
    }
    const Swarm swarm(design, algorithm, static_cast<int>(k), options);
    RobotVerification r = verifyRobots(swarm, exact, true, robotSymmetryObstacle(swarm).empty());
    a.replays.emplace_back(k, std::string(verifier::toString(r.verdict)));
    if (r.verdict == verifier::Verdict::Counterexample) {
      a.robotsInCounterexample = k;
      a.reason = found;
      r.anyRobots = a;
      r.seconds = elapsed();
      return r;
    }
    if (r.verdict == verifier::Verdict::Incomplete) break;  // larger counts go no further
  }
  a.reason = found + "; no exact search of " + std::to_string(search.replayRobots) +
             " robots or fewer replays it (the abstraction may be too coarse)";
  return finish(verifier::Verdict::Incomplete, verifier::Limit::Engine);
}

}  // namespace cairn::planner
