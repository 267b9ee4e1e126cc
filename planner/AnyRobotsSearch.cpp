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
#include <vector>

#include "planner/RobotAlgorithms.h"
#include "planner/RobotSearchParts.h"
#include "planner/protocols/RobotProtocol.h"
#include "verifier/DesignMasks.h"
#include "verifier/MemoryBudget.h"
#include "verifier/search/HashSet.h"
#include "verifier/search/LimitGuard.h"

namespace cairn::planner {

using detail::SafetyCheck;
using geometry::Cell;

namespace {

// Whether the wait-collision argument of docs/robots-any.md covers the algorithm: its robots
// keep nothing beyond their local state, and a step reads the other robots under wait only
// through the wait itself (a move onto a site that holds a robot waits; under wait no robot
// shares a site, so the shared-site rule of RobotStep::mayAttach never holds one up) or, for
// Alg 2, through the row-lock rule, which never refuses the lowest-id robot with a request
// out. The paper's memoryless algorithms 1A, 1C and 2; and 1B, whose steps read the others only
// through the wait, with the further check that every robot's solo run ends (soloEnds).
bool waitArgued(const Swarm& swarm) {
  const RobotAlgorithmInfo& info = swarm.algorithmInfo();
  if (!info.livenessArgued) return false;
  if (swarm.initial().robotMemory.empty())
    return info.markerRules == geometry::Algorithm::A1A ||
           info.markerRules == geometry::Algorithm::A1C ||
           info.markerRules == geometry::Algorithm::A2;
  // 1B: the argument also needs every robot's solo run to end (AnyRobotsSearch's soloEnds),
  // which rests on 1B's count of Locating moves.
  return info.paper && info.markerRules == geometry::Algorithm::A1B;
}

// The algorithms and collision rules the liveness argument of docs/robots-any.md covers: the
// paper's algorithms under share-sites, 1A, 1C and 2 under wait. Empty when it applies, else why
// not.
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
  if (!swarm.options().collisions.shareSites && !waitArgued(swarm))
    return "that the design can still be finished is argued under wait collisions for 1A, 1B, "
           "1C and 2 only, not for " +
           swarm.algorithmInfo().name;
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
  key.append(reinterpret_cast<const char*>(s.blockState.data()), s.blockState.size());
  return key;
}

bool sameShared(const Swarm::State& a, const Swarm::State& b) {
  return a.structure == b.structure && a.misplaced == b.misplaced && a.blockState == b.blockState;
}

// A robot's local state as bytes (every field, its memory summary included: states differ
// exactly when their bytes do).
// A key as the kit's byte-string set takes it.
verifier::search::ByteStringSet::Bytes bytesOf(const std::string& key) {
  return {reinterpret_cast<const std::uint8_t*>(key.data()), key.size()};
}

std::string localKey(const AnyRobotsLocal& l) {
  const RobotState& r = l.robot;
  char b[16];
  b[0] = static_cast<char>(r.phase);
  b[1] = static_cast<char>(static_cast<int>(r.heading) | r.flags << 2);
  std::memcpy(b + 2, &r.x, 2);
  std::memcpy(b + 4, &r.y, 2);
  std::memcpy(b + 6, &r.dx, 2);
  std::memcpy(b + 8, &r.dy, 2);
  std::memcpy(b + 10, &r.counter, 4);
  std::string key(b, 14);
  key.append(reinterpret_cast<const char*>(l.memory.data()),
             l.memory.size() * sizeof(verifier::Word));
  return key;
}

Cell siteOf(const RobotState& r) { return {r.x, r.y}; }

struct SharedState {
  Swarm::State world;  // two robots' slots (and their memory), overwritten per context
  std::uint32_t parent = 0;
  Cell attached{0, 0};  // the block that made it from its parent's world
  std::vector<AnyRobotsLocal> locals;
  verifier::search::ByteStringSet keys;  // localKey of each of `locals`, ids their indices
  // For the memory argument: the local states of the robot that attached the block that made
  // this world (the marker's world: every robot), and per local state those its own steps that
  // attach nothing lead to.
  std::vector<std::uint32_t> lastAttacher;
  std::vector<std::vector<std::uint32_t>> edges;
  // Wait collisions: the most robots that may stand at the structure while the world is this
  // one. An arrival leaves a site of the outer contour free (Swarm::arrivalPoses), and an
  // attachment sends its robot away, so it is the larger of (contour sites - 1) and the most
  // of a parent world less one.
  std::size_t present = 0;
  // The index of `l` in `locals`, added if new; none for a robot no longer at the structure
  // nor away (lost, removed: it never acts again).
  std::optional<std::uint32_t> addLocal(const AnyRobotsLocal& l) {
    if (!l.robot.atStructure() && l.robot.phase != RobotPhase::Away) return std::nullopt;
    const auto [id, isNew] = keys.insert(bytesOf(localKey(l)));
    if (isNew) {
      locals.push_back(l);
      edges.emplace_back();
    }
    return id;
  }
};

// What an attachment from one shared state carries into the next: the site (robots there back
// off), the two robots' states after the step and which of them attached.
struct Attachment {
  Swarm::State world;
  Cell site{0, 0};
  std::vector<AnyRobotsLocal> carried, attachers;
};

class Abstraction {
 public:
  // `guard` (the run's clock, interruption, memory margin and progress pacing) must outlive
  // the abstraction.
  Abstraction(const Swarm& pair, const AnyRobotsOptions& options,
              verifier::search::LimitGuard& guard, bool lastAttacherLiveness)
      : pair_(pair),
        protocol_(pair.protocol()),
        masks_(pair.design()),
        options_(options),
        slice_(pair.initial().robotMemory.size() / 2),
        memory_(slice_ != 0 ? protocol_.memory() : nullptr),
        lastAttacherLiveness_(lastAttacherLiveness),
        waits_(!pair.options().collisions.shareSites),
        guard_(guard) {}

  enum class Outcome { Proved, Unsafe, NotLive, Broken, Limit };

  Outcome run(AnyRobotsAbstraction& a, bool checkLiveness) {
    Swarm::State s0 = pair_.initial();
    // The memory as the abstraction keeps it: the summary of the initial state, none.
    std::fill(s0.robotMemory.begin(), s0.robotMemory.end(), verifier::Word{0});
    pair_.canonicalize(s0);
    layers_.assign(pair_.design().size() + 2, {});
    create(s0, 0, {0, 0});
    // In the marker's world every robot knows the marker, which is all a last attacher would
    // know: the memory argument starts from every robot.
    states_[0].lastAttacher.push_back(*states_[0].addLocal(away()));
    if (SafetyCheck{masks_}(s0) != 0) {
      found_ = 0;
      return Outcome::Unsafe;
    }
    for (std::size_t layer = 0; layer < layers_.size(); ++layer) {
      for (std::size_t k = 0; k < layers_[layer].size(); ++k) {
        const std::uint32_t g = layers_[layer][k];
        depth_ = layer;
        if (const verifier::Limit l = limitNow(); l != verifier::Limit::None) {
          limit_ = l;
          return Outcome::Limit;
        }
        std::map<std::string, Attachment> out;
        if (!pair_.complete(states_[g].world)) {
          if (!close(g, out)) return Outcome::Broken;
          if (limit_ != verifier::Limit::None) return Outcome::Limit;
          if (checkLiveness && !notLive_ &&
              !(lastAttacherLiveness_ ? soloLastAttacher(g) && (!waits_ || soloEnds(g)) : solo(g)))
            notLive_ = g;
          if (waits_ && !waitCycle_ && !noWaitCycle(g)) waitCycle_ = g;
        } else {
          ++complete_;
        }
        SharedState& here = states_[g];
        a.localStates += here.locals.size();
        localStates_ += here.locals.size();
        a.largestLocalSet = std::max<std::uint64_t>(a.largestLocalSet, here.locals.size());
        if (options_.onShared) options_.onShared(here.world, here.locals);
        for (auto& [key, at] : out) {
          const auto [id, isNew] = index_.insert(bytesOf(key));
          if (isNew) {
            create(at.world, g, at.site);
            if (SafetyCheck{masks_}(at.world) != 0) {
              found_ = id;
              return Outcome::Unsafe;
            }
          }
          SharedState& next = states_[id];
          const SharedState& from = states_[g];
          if (from.present > 0) next.present = std::max(next.present, from.present - 1);
          next.addLocal(away());
          for (const AnyRobotsLocal& r : from.locals)
            if (!(r.robot.atStructure() && siteOf(r.robot) == at.site))
              next.addLocal(carry(r, from.world, at.world));
          for (const AnyRobotsLocal& r : at.carried) next.addLocal(r);
          for (const AnyRobotsLocal& r : at.attachers)
            if (const auto i = next.addLocal(r)) next.lastAttacher.push_back(*i);
        }
        // Its local states are no longer needed: only its place on the abstract path is.
        SharedState& done = states_[g];
        std::vector<AnyRobotsLocal>().swap(done.locals);
        done.keys = verifier::search::ByteStringSet();  // its storage too, not only its strings
        std::vector<std::vector<std::uint32_t>>().swap(done.edges);
        std::vector<std::uint32_t>().swap(done.lastAttacher);
      }
    }
    return notLive_ || waitCycle_ ? Outcome::NotLive : Outcome::Proved;
  }

  std::uint64_t sharedStates() const { return states_.size(); }
  std::uint64_t steps() const { return steps_; }
  std::uint64_t complete() const { return complete_; }
  std::size_t depth() const { return depth_; }
  verifier::Limit limit() const { return limit_; }
  const std::string& broken() const { return broken_; }
  std::optional<std::uint32_t> found() const { return found_; }
  std::optional<std::uint32_t> notLive() const { return notLive_; }
  // Wait collisions: the first world where robots may wait for each other in a cycle, and the
  // sites of that cycle.
  std::optional<std::uint32_t> waitCycle() const { return waitCycle_; }
  const std::vector<Cell>& waitCycleSites() const { return waitCycleSites_; }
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
  AnyRobotsLocal away() const {
    return {RobotState{RobotPhase::Away}, std::vector<verifier::Word>(slice_, 0)};
  }
  // Puts `l` in robot slot `slot` of the two-robot state `s`.
  void place(Swarm::State& s, std::size_t slot, const AnyRobotsLocal& l) const {
    s.robots[slot] = l.robot;
    std::copy(l.memory.begin(), l.memory.end(), s.robotMemory.begin() + slot * slice_);
  }
  AnyRobotsLocal localOf(const Swarm::State& s, std::size_t slot) const {
    AnyRobotsLocal l{s.robots[slot], {}};
    l.memory.assign(s.robotMemory.begin() + slot * slice_,
                    s.robotMemory.begin() + (slot + 1) * slice_);
    return l;
  }

  void create(const Swarm::State& world, std::uint32_t parent, Cell site) {
    SharedState s;
    s.world = world;
    s.world.robots.assign(2, RobotState{RobotPhase::Away});
    s.world.robotMemory.assign(2 * slice_, 0);
    s.parent = parent;
    s.attached = site;
    if (waits_) {
      std::vector<Cell> sites;
      for (const geometry::Pose& p : pair_.outerContour(world)) sites.push_back(p.site);
      std::sort(sites.begin(), sites.end(), geometry::rowMajorLess);
      sites.erase(std::unique(sites.begin(), sites.end()), sites.end());
      s.present = sites.empty() ? 0 : sites.size() - 1;
    }
    const std::uint32_t id = static_cast<std::uint32_t>(states_.size());
    if (id == 0) index_.insert(bytesOf(sharedKey(world)));
    states_.push_back(std::move(s));
    layers_[std::min(layers_.size() - 1, pair_.blocks(world))].push_back(id);
  }

  // The run's limits at one of its safe points: the clock and an interruption, --max-states (of
  // the shared states), the memory margin; a progress report when one is due.
  verifier::Limit limitNow() {
    const double now = guard_.elapsed();
    if (const verifier::Limit l = guard_.clock(); l != verifier::Limit::None) return l;
    if (guard_.overStates(states_.size())) return verifier::Limit::States;
    const std::uint64_t resident = verifier::residentBytes();
    peakBytes_ = std::max(peakBytes_, resident);
    guard_.progressAt(now, [&] {
      verifier::SearchProgress p;
      p.layer = depth_;
      p.states = localStates_;
      p.seconds = now;
      p.memoryBytes = resident;
      return p;
    });
    if (guard_.memoryNear()) return verifier::Limit::Memory;
    return verifier::Limit::None;
  }

  // Robot r's steps from the abstract two-robot state `s`, as the real step machine computes
  // them. A protocol whose robots remember is asked its memory questions that r's step reads
  // (r's own, and those of a robot on r's site that attaching there reads: the same reads as
  // the memory abstraction's, planner/MemoryAbstraction.cpp); the adversary gives every
  // combination of answers, and each result is summarized again.
  void stepsOf(const Swarm::State& s, std::size_t r, std::vector<Swarm::Successor>& out) {
    ++steps_;
    if (!memory_) {
      pair_.successors(s, r, out, false);
      return;
    }
    asked_.clear();
    memory_->memoryQuestions(s, asked_);
    reads_.clear();
    const RobotState& me = s.robots[r];
    for (std::size_t i = 0; i < asked_.size(); ++i) {
      const RobotState& q = s.robots[asked_[i].robot];
      if (asked_[i].robot == r ||
          (asked_[i].readOnSite && me.atStructure() && q.x == me.x && q.y == me.y))
        reads_.push_back(i);
    }
    for (std::uint32_t combo = 0; combo < (1u << reads_.size()); ++combo) {
      std::uint32_t answers = 0;
      for (std::size_t j = 0; j < reads_.size(); ++j)
        if (combo >> j & 1u) answers |= 1u << reads_[j];
      Swarm::State concrete = s;
      memory_->assumeMemory(concrete, asked_, answers);
      const std::size_t first = out.size();
      pair_.successors(concrete, r, out, false);
      for (std::size_t i = first; i < out.size(); ++i) memory_->summarizeMemory(s, r, out[i].state);
    }
  }

  // The summary of a robot in local state `l` that stands by while another robot attaches a
  // block, world `from` becoming world `to` (the memory summary of a robot that does not act
  // depends on its own state and the two worlds only: take() checks it on every attachment).
  AnyRobotsLocal carry(const AnyRobotsLocal& l, const Swarm::State& from,
                       const Swarm::State& to) const {
    if (!memory_) return l;
    Swarm::State before = from, after = to;
    before.robots.assign(2, RobotState{RobotPhase::Away});
    before.robotMemory.assign(2 * slice_, 0);
    place(before, 1, l);
    after.robots = before.robots;
    after.robotMemory = before.robotMemory;
    memory_->summarizeMemory(before, 0, after);
    pair_.canonicalize(after);
    return localOf(after, 1);
  }

  // Every robot step from shared state g, beside every companion it may read; new local states
  // are added to g's set until none is new. Attachments go to `out` by the next world's key.
  // False when a step breaks the contract the abstraction rests on (`broken_` says how).
  bool close(std::uint32_t g, std::map<std::string, Attachment>& out) {
    Swarm::State ctx = states_[g].world;
    std::vector<Swarm::Successor> next;
    for (std::size_t i = 0; i < states_[g].locals.size(); ++i) {
      for (std::size_t j = 0; j <= i; ++j) {
        for (int order = 0; order < (i == j ? 1 : 2); ++order) {
          const std::size_t at[2] = {order == 0 ? i : j, order == 0 ? j : i};
          // Copies: adding local states may move the vector.
          place(ctx, 0, AnyRobotsLocal(states_[g].locals[at[0]]));
          place(ctx, 1, AnyRobotsLocal(states_[g].locals[at[1]]));
          for (std::size_t r = 0; r < 2; ++r) {
            const RobotState& me = ctx.robots[r];
            const RobotState& other = ctx.robots[1 - r];
            // An arrival reads the others only to refuse poses: taken alone it has them all.
            if (me.phase == RobotPhase::Away && other.phase != RobotPhase::Away) continue;
            if (me.phase != RobotPhase::Away && other.phase != RobotPhase::Away &&
                !protocol_.mayReadRobot(ctx, r, 1 - r))
              continue;  // the same steps as beside no companion
            next.clear();
            stepsOf(ctx, r, next);
            for (Swarm::Successor& t : next)
              if (!take(g, ctx, r, static_cast<std::uint32_t>(at[r]), t.state, out)) return false;
          }
        }
      }
      if ((i & 63) == 63) {
        if (const verifier::Limit l = limitNow(); l != verifier::Limit::None) {
          limit_ = l;
          return true;  // run() stops
        }
      }
    }
    return true;
  }

  bool take(std::uint32_t g, const Swarm::State& before, std::size_t r, std::uint32_t from,
            Swarm::State after, std::map<std::string, Attachment>& out) {
    pair_.canonicalize(after);
    const std::size_t q = 1 - r;
    SharedState& here = states_[g];
    const AnyRobotsLocal other = localOf(before, q), otherAfter = localOf(after, q);
    if (sameShared(before, after)) {
      if (!(otherAfter == other)) {
        broken_ = "a step of one robot changed another robot's state without attaching";
        return false;
      }
      if (const auto to = here.addLocal(localOf(after, r)); to && lastAttacherLiveness_)
        here.edges[from].push_back(*to);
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
    const RobotState& o = other.robot;
    const bool displaced =
        o.atStructure() && siteOf(o) == site && otherAfter.robot == RobotState{RobotPhase::Away};
    if (!displaced && !(otherAfter == carry(other, before, after))) {
      broken_ =
          "an attachment changed another robot's state other than by sending it from the "
          "attached site (or as its memory summary says of a robot standing by)";
      return false;
    }
    Attachment& at = out[sharedKey(after)];
    if (at.carried.empty()) {
      at.world = after;
      at.site = site;
    }
    at.attachers.push_back(localOf(after, r));
    at.carried.push_back(otherAfter);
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
    verifier::search::ByteStringSet onPath;
    std::vector<Swarm::Successor> next;
    for (const AnyRobotsLocal& start : here.locals) {
      if (!start.robot.atStructure()) continue;
      path.clear();
      onPath.clear();
      RobotState cur = start.robot;
      bool result = false;
      for (;;) {
        std::string key = localKey({cur, {}});
        if (auto it = attaches.find(key); it != attaches.end()) {
          result = it->second;
          break;
        }
        if (!onPath.insert(bytesOf(key)).second) break;  // walks round for good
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
        notLiveRobot_ = std::string(toString(start.robot.phase)) + " at " +
                        geometry::toString(start.robot.pose());
        return false;
      }
    }
    return true;
  }

  // Wait collisions (docs/robots-any.md, "Wait collisions"): whether no set of robots in world g
  // can each wait to move onto the site of the next. A robot waits only on a move (a right turn
  // stays on its site, and under wait no robot shares its site, so none holds up an
  // attachment); the move of a robot in local state l is the perimeter step from its pose, so
  // such robots stand on distinct sites s1 .. sn with the move from some state of L(g) on s_i
  // leading to s_(i+1): a cycle of n sites in the graph of those moves, with n at most the
  // robots that may stand at the structure. Fails (and records the cycle) when the graph's
  // shortest cycle is that short.
  bool noWaitCycle(std::uint32_t g) {
    const SharedState& here = states_[g];
    const auto occupied = [&](Cell c) { return pair_.occupied(here.world, c); };
    std::map<Cell, std::uint32_t, decltype(&geometry::rowMajorLess)> index(geometry::rowMajorLess);
    std::vector<Cell> sites;
    std::vector<std::vector<std::uint32_t>> out;
    const auto node = [&](Cell c) {
      auto [it, isNew] = index.try_emplace(c, static_cast<std::uint32_t>(sites.size()));
      if (isNew) {
        sites.push_back(c);
        out.emplace_back();
      }
      return it->second;
    };
    for (const AnyRobotsLocal& l : here.locals) {
      if (!l.robot.atStructure()) continue;
      const geometry::Pose pose = l.robot.pose();
      const geometry::PerimeterMove move = geometry::nextMove(pose, occupied);
      if (move == geometry::PerimeterMove::TurnRight) continue;
      const std::uint32_t from = node(pose.site);
      const std::uint32_t to = node(geometry::apply(pose, move).site);
      if (std::find(out[from].begin(), out[from].end(), to) == out[from].end())
        out[from].push_back(to);
    }
    // The shortest cycle through each site, by a breadth-first search from it; the shortest of
    // all is kept (the fewest robots that might wait in it).
    std::vector<std::uint32_t> dist(sites.size()), parent(sites.size());
    std::vector<std::uint32_t> queue;
    constexpr std::uint32_t kUnseen = ~std::uint32_t{0};
    std::size_t shortest = here.present + 1;  // longer cycles need more robots than stand here
    for (std::uint32_t s = 0; s < sites.size(); ++s) {
      std::fill(dist.begin(), dist.end(), kUnseen);
      queue.assign(1, s);
      dist[s] = 0;
      bool closed = false;
      for (std::size_t k = 0; k < queue.size() && !closed; ++k) {
        const std::uint32_t u = queue[k];
        if (dist[u] + 1 >= shortest) break;
        for (std::uint32_t v : out[u]) {
          if (v == s) {
            // A cycle of dist[u] + 1 sites: s .. u, then back to s.
            shortest = dist[u] + 1;
            waitCycleSites_.clear();
            for (std::uint32_t w = u; w != s; w = parent[w]) waitCycleSites_.push_back(sites[w]);
            waitCycleSites_.push_back(sites[s]);
            std::reverse(waitCycleSites_.begin(), waitCycleSites_.end());
            closed = true;
            break;
          }
          if (dist[v] != kUnseen) continue;
          dist[v] = dist[u] + 1;
          parent[v] = u;
          queue.push_back(v);
        }
      }
    }
    return shortest > here.present;
  }

  // The memory argument's solo check (docs/robots-any.md): every local state that the robot
  // which attached the last block may be in (its seeds and their closure under its own steps
  // beside any companion) attaches a block within finitely many of its own steps alone on g,
  // whatever the adversary answers its memory questions. An away state arrives first (every
  // pose). A cycle of local states, a state that cannot act and a robot that gets lost fail.
  bool soloLastAttacher(std::uint32_t g) {
    const SharedState& here = states_[g];
    std::vector<char> reached(here.locals.size(), 0);
    std::vector<std::uint32_t> todo = here.lastAttacher;
    for (std::uint32_t i : todo) reached[i] = 1;
    for (std::size_t k = 0; k < todo.size(); ++k)
      for (std::uint32_t j : here.edges[todo[k]])
        if (!reached[j]) {
          reached[j] = 1;
          todo.push_back(j);
        }
    Swarm::State ctx = here.world;
    place(ctx, 1, away());
    std::unordered_map<std::string, char> mark;  // 1 on the path, 2 attaches, 3 does not
    const std::function<bool(const AnyRobotsLocal&)> attaches = [&](const AnyRobotsLocal& l) {
      std::string key = localKey(l);
      if (auto it = mark.find(key); it != mark.end()) return it->second == 2;
      mark[key] = 1;
      Swarm::State s = ctx;
      place(s, 0, l);
      bool ok = true;
      std::vector<Swarm::Successor> next;
      std::vector<MemoryQuestion> asked;  // robot 0's: the other slot is away
      if (memory_) memory_->memoryQuestions(s, asked);
      for (std::uint32_t answers = 0; ok && answers < (1u << asked.size()); ++answers) {
        Swarm::State concrete = s;
        if (memory_) memory_->assumeMemory(concrete, asked, answers);
        next.clear();
        pair_.successors(concrete, 0, next, false);
        ok = !next.empty();
        for (Swarm::Successor& t : next) {
          if (!sameShared(s, t.state)) continue;  // attaches
          if (memory_) memory_->summarizeMemory(s, 0, t.state);
          pair_.canonicalize(t.state);
          const AnyRobotsLocal after = localOf(t.state, 0);
          if (!after.robot.atStructure() || !attaches(after)) {
            ok = false;
            break;
          }
        }
      }
      mark[key] = ok ? 2 : 3;
      return ok;
    };
    for (std::uint32_t i : todo) {
      const AnyRobotsLocal start = here.locals[i];
      if (!attaches(start)) {
        notLiveRobot_ = "that attached the last block, " +
                        std::string(toString(start.robot.phase)) +
                        (start.robot.atStructure() ? " at " + geometry::toString(start.robot.pose())
                                                   : std::string()) +
                        ",";
        return false;
      }
    }
    return true;
  }

  // Wait collisions, robots that remember (docs/robots-any.md, "Wait collisions, 1B"): every
  // robot at the structure, not only the one that attached last, ends its solo run on g within
  // finitely many of its own steps, whatever the adversary answers: it attaches or it is lost
  // (and leaves the structure). A Locating robot's concrete count of moves reaches a tour of
  // the fixed contour within finitely many steps, so a cycle of Locating states (the adversary
  // saying "not yet a full tour" for good) is no concrete run; every other cycle is, so it
  // fails, as do a state that cannot act alone and a step from a located robot back to
  // Locating (which would let a cycle pass through both).
  bool soloEnds(std::uint32_t g) {
    const SharedState& here = states_[g];
    Swarm::State ctx = here.world;
    place(ctx, 1, away());
    verifier::search::ByteStringSet index;  // localKey of each of `nodes`, ids their indices
    std::vector<AnyRobotsLocal> nodes;
    std::vector<std::vector<std::uint32_t>> succ;
    const auto node = [&](const AnyRobotsLocal& l) {
      const auto [id, isNew] = index.insert(bytesOf(localKey(l)));
      if (isNew) {
        nodes.push_back(l);
        succ.emplace_back();
      }
      return id;
    };
    const auto fail = [&](const AnyRobotsLocal& l, const char* why) {
      notLiveRobot_ = std::string(toString(l.robot.phase)) + " at " +
                      geometry::toString(l.robot.pose()) + " (" + why + "),";
      return false;
    };
    for (const AnyRobotsLocal& l : here.locals)
      if (l.robot.atStructure()) node(l);
    std::vector<Swarm::Successor> next;
    std::vector<MemoryQuestion> asked;
    for (std::uint32_t n = 0; n < nodes.size(); ++n) {
      const AnyRobotsLocal l = nodes[n];  // a copy: node() may move the vector
      Swarm::State s = ctx;
      place(s, 0, l);
      asked.clear();
      if (memory_) memory_->memoryQuestions(s, asked);
      for (std::uint32_t answers = 0; answers < (1u << asked.size()); ++answers) {
        Swarm::State concrete = s;
        if (memory_) memory_->assumeMemory(concrete, asked, answers);
        next.clear();
        pair_.successors(concrete, 0, next, false);
        if (next.empty()) return fail(l, "it cannot act alone");
        for (Swarm::Successor& t : next) {
          if (!sameShared(s, t.state)) continue;  // attaches
          if (memory_) memory_->summarizeMemory(s, 0, t.state);
          pair_.canonicalize(t.state);
          const AnyRobotsLocal after = localOf(t.state, 0);
          if (!after.robot.atStructure()) continue;  // lost: it leaves the structure
          if (l.robot.phase != RobotPhase::Locating && after.robot.phase == RobotPhase::Locating)
            return fail(l, "a located robot starts locating again");
          const std::uint32_t to = node(after);
          if (std::find(succ[n].begin(), succ[n].end(), to) == succ[n].end()) succ[n].push_back(to);
        }
      }
    }
    // No cycle among the located states: remove, again and again, those with no successor
    // among the remaining located states (Kahn's order); any left lie on or lead to a cycle.
    const auto located = [&](std::uint32_t n) {
      return nodes[n].robot.phase != RobotPhase::Locating;
    };
    std::vector<std::uint32_t> pending(nodes.size(), 0);
    std::vector<std::vector<std::uint32_t>> pred(nodes.size());
    std::vector<std::uint32_t> ready;
    std::size_t remaining = 0;
    for (std::uint32_t n = 0; n < nodes.size(); ++n) {
      if (!located(n)) continue;
      ++remaining;
      for (std::uint32_t m : succ[n])
        if (located(m)) {
          ++pending[n];
          pred[m].push_back(n);
        }
      if (pending[n] == 0) ready.push_back(n);
    }
    for (std::size_t k = 0; k < ready.size(); ++k) {
      --remaining;
      for (std::uint32_t p : pred[ready[k]])
        if (--pending[p] == 0) ready.push_back(p);
    }
    if (remaining != 0)
      for (std::uint32_t n = 0; n < nodes.size(); ++n)
        if (located(n) && pending[n] != 0) return fail(nodes[n], "it walks round for good");
    return true;
  }

  const Swarm& pair_;
  const RobotProtocol& protocol_;
  verifier::DesignMasks masks_;
  const AnyRobotsOptions& options_;
  std::size_t slice_;  // the words of one robot's memory (Swarm::State::robotMemory)
  // The robots remember and the protocol summarizes what they remember: the memory
  // abstraction's summary is kept and the adversary answers what a step reads. A protocol that
  // keeps robot state without a memory part has that state carried exactly in the local state.
  const ProtocolMemory* memory_;
  bool lastAttacherLiveness_;
  bool waits_;  // wait collisions: a move onto a site that holds a robot waits
  verifier::search::LimitGuard& guard_;
  std::vector<SharedState> states_;
  verifier::search::ByteStringSet index_;  // sharedKey of each of states_, ids their indices
  std::vector<std::vector<std::uint32_t>> layers_;
  std::vector<MemoryQuestion> asked_;
  std::vector<std::size_t> reads_;
  std::uint64_t steps_ = 0, complete_ = 0, peakBytes_ = 0, localStates_ = 0;
  std::size_t depth_ = 0;
  verifier::Limit limit_ = verifier::Limit::None;
  std::string broken_, notLiveRobot_;
  std::optional<std::uint32_t> found_, notLive_, waitCycle_;
  std::vector<Cell> waitCycleSites_;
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

std::string anyRobotsObstacle(const Swarm&) {
  // Robots that remember (1B) are covered through the memory abstraction's summary.
  return {};
}

RobotVerification verifyAnyRobots(const geometry::ShapeMap& design,
                                  const RobotAlgorithmInfo& algorithm, const SwarmOptions& options,
                                  const AnyRobotsOptions& search) {
  // One clock, interruption check, memory margin and progress pacing for the whole run: the
  // abstraction polls it, and the replays get what is left of the time.
  verifier::search::LimitGuard guard(search);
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
  const bool remembers = !pair.initial().robotMemory.empty();
  const bool waits = !options.collisions.shareSites;
  if (!liveness.empty())
    a.fairness = "";
  else if (waits && remembers)
    a.fairness =
        "a free scheduler, as for --robots K: from every reachable state some schedule finishes "
        "the design (wait: the robots at the structure that can act are run until one attaches "
        "or each is lost, then the robot that attached the last block, which knows it, arrives "
        "and attaches alone; no robots can wait for each other in a cycle, as a robot stands on "
        "a site of its own and fewer robots than contour sites stand at the structure; "
        "docs/robots-any.md)";
  else if (waits)
    a.fairness =
        "a free scheduler, as for --robots K: from every reachable state some schedule finishes "
        "the design (wait: the robots at the structure that can act are run until one attaches, "
        "a robot with a row-lock request out at once, the lowest id first; an arriving robot "
        "when none is there; no robots can wait for each other in a cycle, as a robot stands on "
        "a site of its own and fewer robots than contour sites stand at the structure; "
        "docs/robots-any.md)";
  else if (remembers)
    a.fairness =
        "a free scheduler, as for --robots K: from every reachable state some schedule finishes "
        "the design (share-sites: the robot that attached the last block, which knows it, "
        "attaches next or a robot on its site does, robots passing its site moved aside; "
        "docs/robots-any.md)";
  else
    a.fairness =
        "a free scheduler, as for --robots K: from every reachable state some schedule finishes "
        "the design (share-sites: the lowest-id robot at the structure attaches next, robots "
        "passing its site moved aside; docs/robots-any.md)";
  if (const std::string why = anyRobotsObstacle(pair); !why.empty()) {
    a.reason = why;
    v.verdict = verifier::Verdict::Incomplete;
    v.limit = verifier::Limit::Engine;
    v.anyRobots = a;
    v.seconds = guard.elapsed();
    return v;
  }
  if (design.size() > verifier::kMaxVerifierCells)
    throw std::length_error("the design has more than " +
                            std::to_string(verifier::kMaxVerifierCells) + " cells");

  // Robots that remember: the progress argument follows the robot that attached the last block.
  std::string found;
  {
    // Scoped: its tables are freed before the replays run.
    Abstraction abs(pair, search, guard, remembers);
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
      v.seconds = guard.elapsed();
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
    if (outcome == Abstraction::Outcome::Unsafe) {
      const std::uint32_t g = *abs.found();
      found = "the abstraction reaches " +
              propertiesText(SafetyCheck{verifier::DesignMasks(design)}(abs.world(g))) +
              " after attaching " + cellsText(abs.pathTo(g));
    } else {
      a.safetyProved = true;
      found =
          "no reachable state has a misplaced block, a blocked or a trapped site, for every "
          "number of robots; but ";
      if (const auto g = abs.notLive())
        found += "a robot " + abs.notLiveRobot() + " on the structure after attaching " +
                 cellsText(abs.pathTo(*g)) + " never attaches when alone";
      else
        found += std::to_string(abs.waitCycleSites().size()) + " robots on " +
                 cellsText(abs.waitCycleSites()) + " after attaching " +
                 cellsText(abs.pathTo(*abs.waitCycle())) +
                 " may each wait for the next to move (wait collisions)";
    }
  }

  const auto incomplete = [&](verifier::Limit limit, const std::string& why) {
    a.reason = found + "; " + why;
    v.verdict = verifier::Verdict::Incomplete;
    v.limit = limit;
    v.anyRobots = a;
    v.seconds = guard.elapsed();
    return v;
  };
  for (std::size_t k = 1; k <= search.replayRobots; ++k) {
    InterleavingOptions exact = search;
    if (search.timeLimitSeconds > 0) {
      exact.timeLimitSeconds = search.timeLimitSeconds - guard.elapsed();
      if (exact.timeLimitSeconds <= 0)
        return incomplete(verifier::Limit::Time,
                          "--time-limit ran out before the exact search of " + std::to_string(k) +
                              (k == 1 ? " robot" : " robots") + " could replay it");
    }
    // A replay may need far more memory than the abstraction: it gets its own cap above what
    // the process holds now, within the run's --max-memory.
    const std::uint64_t held = verifier::residentBytes();
    bool ownCap = false;
    if (search.replayMemoryBytes > 0) {
      const std::uint64_t cap = held + search.replayMemoryBytes;
      if (exact.maxMemoryBytes == 0 || cap < exact.maxMemoryBytes) {
        exact.maxMemoryBytes = cap;
        ownCap = true;
      }
    }
    const Swarm swarm(design, algorithm, static_cast<int>(k), options);
    RobotVerification r = verifyRobots(swarm, exact, true, robotSymmetryObstacle(swarm).empty());
    a.replays.emplace_back(k, std::string(verifier::toString(r.verdict)));
    if (r.verdict == verifier::Verdict::Counterexample) {
      a.robotsInCounterexample = k;
      a.reason = found;
      r.anyRobots = a;
      r.seconds = guard.elapsed();
      return r;
    }
    if (r.verdict == verifier::Verdict::Incomplete) {
      // Larger counts go no further.
      const std::string who =
          "the exact search of " + std::to_string(k) + (k == 1 ? " robot" : " robots");
      if (r.limit == verifier::Limit::Memory && ownCap)
        return incomplete(verifier::Limit::Engine,
                          who + " stopped at the replays' memory cap (" +
                              std::to_string(search.replayMemoryBytes >> 20) + " MB above the " +
                              std::to_string(held >> 20) + " MB the run held) before it decided");
      return incomplete(
          r.limit, who + " stopped at " + verifier::limitPhrase(r.limit) + " before it decided");
    }
  }
  return incomplete(verifier::Limit::Engine,
                    "no exact search of " + std::to_string(search.replayRobots) +
                        " robots or fewer replays it (the abstraction may be too coarse)");
}

}  // namespace cairn::planner
