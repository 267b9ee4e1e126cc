#include "planner/Swarm.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cassert>
#include <optional>
#include <stdexcept>

#include "verifier/Alg1Step.h"
#include "verifier/rules/Alg1.h"
#include "verifier/rules/Alg2.h"

namespace cairn::planner {

using geometry::Cell;
using geometry::Direction;
using geometry::Pose;
using verifier::CellSetRef;
using verifier::CellSetView;
using verifier::Word;

std::string_view toString(RobotPhase p) {
  switch (p) {
    case RobotPhase::Away:
      return "away";
    case RobotPhase::Locating:
      return "locating";
    case RobotPhase::Seeking:
      return "seeking";
    case RobotPhase::Lost:
      return "lost";
    case RobotPhase::Removed:
      return "removed";
  }
  return "?";
}

namespace {

// The world a robot running Alg 1 sees, in its believed frame: occupancy is sensed (the true cell
// is the believed one minus the robot's error), the design is read at the believed cell.
struct BeliefWorld {
  const Swarm& swarm;
  const Swarm::State& state;
  Cell error;  // believed - true

  bool occupied(Cell believed) const { return swarm.occupied(state, believed - error); }
  bool inDesign(Cell believed) const { return swarm.design().contains(believed); }
};

std::string robotName(std::size_t r) { return "robot " + std::to_string(r); }

}  // namespace

struct Swarm::Impl {
  std::size_t cells = 0;
  std::size_t words = 0;
  std::unique_ptr<verifier::RuleSet> alg1Any;     // alg1 variant 1B: robots starting anywhere
  std::unique_ptr<verifier::RuleSet> alg1Marker;  // alg1 variant 1A (1A only)
  std::unique_ptr<verifier::RuleSet> alg2;        // alg2 or alg2-fixed (2 only)
  std::optional<Pose> markerEdgePose;             // 1A: where position is established
  std::size_t markerIndex = 0;
  // Tells this swarm's entries in the per-thread contour cache from those of other swarms (an
  // address could be reused by a later swarm; a serial number is not).
  std::uint64_t serial = 0;
};

namespace {
std::atomic<std::uint64_t> nextSwarmSerial{1};
}  // namespace

Swarm::Swarm(const geometry::ShapeMap& design, geometry::Algorithm algorithm, int robots,
             SwarmOptions options)
    : design_(design),
      algorithm_(algorithm),
      robots_(robots < 0 ? 0 : static_cast<std::size_t>(robots)),
      options_(options),
      impl_(std::make_unique<Impl>()) {
  if (design_.empty()) throw std::invalid_argument("swarm: empty design");
  if (robots < 1) throw std::invalid_argument("swarm: at least one robot is needed");
  if (options_.travelTicks < 1) throw std::invalid_argument("swarm: travel ticks must be >= 1");
  impl_->cells = design_.size();
  impl_->words = verifier::wordsFor(design_.size());
  impl_->markerIndex = static_cast<std::size_t>(design_.indexOf({0, 0}));
  impl_->serial = nextSwarmSerial.fetch_add(1, std::memory_order_relaxed);
  if (algorithm_ == geometry::Algorithm::A2) {
    impl_->alg2 = verifier::makeAlg2(design_, options_.alg2Literal ? verifier::Alg2Variant::Literal
                                                                   : verifier::Alg2Variant::Fixed);
  } else {
    const auto& info = verifier::alg1RuleSet();
    impl_->alg1Any = info.make(design_, "1B");
    if (algorithm_ == geometry::Algorithm::A1A) {
      impl_->alg1Marker = info.make(design_, "1A");  // throws without a usable marker-edge
      const Direction edge = *design_.markerEdge();
      impl_->markerEdgePose =
          Pose{geometry::neighbour({0, 0}, edge), geometry::rightOf(geometry::opposite(edge))};
    }
  }
}

Swarm::~Swarm() = default;
Swarm::Swarm(Swarm&&) noexcept = default;

std::string Swarm::protocolName() const {
  if (algorithm_ != geometry::Algorithm::A2) return {};
  return options_.alg2Literal ? "alg2" : "alg2-fixed";
}

Swarm::State Swarm::initial() const {
  State s;
  s.structure.assign(impl_->words, 0);
  s.structure[impl_->markerIndex >> 6] |= Word{1} << (impl_->markerIndex & 63);
  if (impl_->alg2) {
    s.faces.assign(impl_->alg2->protocolBytes(), 0);
    impl_->alg2->initialProtocol(s.faces);
  }
  s.robots.assign(robots_, RobotState{});
  for (RobotState& r : s.robots) r.counter = static_cast<std::uint32_t>(options_.travelTicks);
  if (algorithm_ == geometry::Algorithm::A1B) {
    s.labels.assign(robots_ * 2 * impl_->words, 0);
    for (std::size_t r = 0; r < robots_; ++r)
      s.labels[r * 2 * impl_->words + (impl_->markerIndex >> 6)] |= Word{1}
                                                                    << (impl_->markerIndex & 63);
  }
  return s;
}

void Swarm::encode(const State& s, std::vector<std::uint8_t>& out) const {
  // Little-endian fields, written through a pointer into space sized once (the verifier encodes
  // every successor; byte-wise push_back was a visible part of its time).
  const std::size_t start = out.size();
  out.resize(start + 8 * s.structure.size() + 4 + 8 * s.misplaced.size() + s.faces.size() +
             14 * s.robots.size() + 8 * s.labels.size());
  std::uint8_t* at = out.data() + start;
  const auto put = [&at](std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) *at++ = static_cast<std::uint8_t>(v >> (8 * i));
  };
  for (Word w : s.structure) put(w, 8);
  put(s.misplaced.size(), 4);
  for (Cell c : s.misplaced) {
    put(static_cast<std::uint32_t>(c.x), 4);
    put(static_cast<std::uint32_t>(c.y), 4);
  }
  at = std::copy(s.faces.begin(), s.faces.end(), at);
  for (const RobotState& r : s.robots) {
    put(static_cast<std::uint8_t>(r.phase), 1);
    put(static_cast<std::uint8_t>(r.heading) | (r.seenRowStart ? 4u : 0u) |
            (r.requesting ? 8u : 0u),
        1);
    put(static_cast<std::uint16_t>(r.x), 2);
    put(static_cast<std::uint16_t>(r.y), 2);
    put(static_cast<std::uint16_t>(r.dx), 2);
    put(static_cast<std::uint16_t>(r.dy), 2);
    put(r.counter, 4);
  }
  for (Word w : s.labels) put(w, 8);
  assert(at == out.data() + out.size());
}

bool Swarm::occupied(const State& s, Cell c) const {
  const int i = design_.indexOf(c);
  if (i >= 0) return CellSetView{s.structure}.test(static_cast<std::size_t>(i));
  return !s.misplaced.empty() &&
         std::binary_search(s.misplaced.begin(), s.misplaced.end(), c, geometry::rowMajorLess);
}

bool Swarm::complete(const State& s) const {
  return s.misplaced.empty() && CellSetView{s.structure}.count() == impl_->cells;
}

std::size_t Swarm::blocks(const State& s) const {
  return CellSetView{s.structure}.count() + s.misplaced.size();
}

std::vector<Cell> Swarm::structure(const State& s) const {
  std::vector<Cell> out;
  const CellSetView p{s.structure};
  for (std::size_t i = 0; i < impl_->cells; ++i)
    if (p.test(i)) out.push_back(design_.cells()[i]);
  out.insert(out.end(), s.misplaced.begin(), s.misplaced.end());
  std::sort(out.begin(), out.end(), geometry::rowMajorLess);
  return out;
}

namespace {

// The outer contour of the current structure (design blocks and misplaced ones), traced afresh.
std::vector<Pose> traceOuterContour(const Swarm& swarm, const Swarm::State& s) {
  const auto occ = [&](Cell c) { return swarm.occupied(s, c); };
  // The south-westmost block: the first design block (cells are row-major from the south) or a
  // misplaced one further south-west.
  std::optional<Cell> lowest;
  for (std::size_t w = 0; w < s.structure.size() && !lowest; ++w)
    if (s.structure[w])
      lowest = swarm.design()
                   .cells()[w * 64 + static_cast<std::size_t>(std::countr_zero(s.structure[w]))];
  for (Cell c : s.misplaced)
    if (!lowest || geometry::rowMajorLess(c, *lowest)) lowest = c;
  return geometry::contour(geometry::outerPoseBelow(*lowest), occ);
}

// The outer contour is a function of the attached blocks alone (structure and misplaced), yet it
// is asked for per arrival and per 1B Locating step, by the exhaustive verifier for every robot
// of every state and by the simulator twice per arrival: tracing it was most of their time.
// Each thread keeps the last few contours it traced (the verifier calls from several threads;
// a Swarm stays immutable). The result is exactly traceOuterContour's.
// The reference is valid until this thread's next call.
struct ContourCacheEntry {
  std::uint64_t swarm = 0;  // Impl::serial; 0 = empty
  std::vector<Word> structure;
  std::vector<Cell> misplaced;
  std::vector<Pose> contour;
};
constexpr std::size_t kContourCacheSize = 4;

const std::vector<Pose>& outerContourOf(const Swarm& swarm, std::uint64_t serial,
                                        const Swarm::State& s) {
  thread_local std::array<ContourCacheEntry, kContourCacheSize> cache;
  thread_local std::size_t nextSlot = 0;
  for (const ContourCacheEntry& e : cache)
    if (e.swarm == serial && e.structure == s.structure && e.misplaced == s.misplaced)
      return e.contour;
  ContourCacheEntry& e = cache[nextSlot];
  nextSlot = (nextSlot + 1) % kContourCacheSize;
  e.swarm = 0;  // stays empty should tracing throw
  e.contour = traceOuterContour(swarm, s);
  e.structure.assign(s.structure.begin(), s.structure.end());
  e.misplaced.assign(s.misplaced.begin(), s.misplaced.end());
  e.swarm = serial;
  return e.contour;
}

bool robotAt(const Swarm::State& s, Cell site, std::size_t except) {
  for (std::size_t q = 0; q < s.robots.size(); ++q) {
    const RobotState& o = s.robots[q];
    if (q != except && o.atStructure() && o.x == site.x && o.y == site.y) return true;
  }
  return false;
}

}  // namespace

std::vector<Pose> Swarm::arrivalPoses(const State& s) const {
  if (complete(s)) return {};
  const std::vector<Pose>& poses = outerContourOf(*this, impl_->serial, s);
  if (options_.collisions.shareSites) return poses;
  // Wait semantics: arrive only on a free site, and leave at least one contour site free so that
  // the robots on the contour cannot all wait for each other.
  std::vector<Cell> sites;
  for (const Pose& p : poses) sites.push_back(p.site);
  std::sort(sites.begin(), sites.end(), geometry::rowMajorLess);
  sites.erase(std::unique(sites.begin(), sites.end()), sites.end());
  std::size_t present = 0;
  for (const RobotState& o : s.robots) present += o.atStructure() ? 1 : 0;
  if (present + 1 >= sites.size()) return {};
  std::vector<Pose> free;
  for (const Pose& p : poses)
    if (!robotAt(s, p.site, s.robots.size())) free.push_back(p);
  return free;
}

// ---------------------------------------------------------------------------------------------
// The step. Everything is decided on copies first; `s` is written only when the robot acts, so
// "cannot act" leaves the state untouched.

namespace {

struct Alg2Request {
  std::vector<std::pair<std::size_t, Direction>> lines;  // (asker block, face toward the site)
  std::vector<std::vector<std::size_t>> paths;           // the blocks each lock travels through
};

// The arrival of Away robot r at pose p (one of arrivalPoses(s)): the Away case of step(), shared
// with successors(), which computes the arrival poses once for all its choices. Counts nothing.
void arrive(const Swarm& swarm, std::size_t words, Swarm::State& s, std::size_t r, Pose p,
            std::string* label) {
  RobotState& rb = s.robots[r];
  rb.x = static_cast<std::int16_t>(p.site.x);
  rb.y = static_cast<std::int16_t>(p.site.y);
  rb.heading = p.heading;
  rb.seenRowStart = false;
  rb.requesting = false;
  rb.dx = rb.dy = 0;
  rb.counter = 0;
  const geometry::Algorithm a = swarm.algorithm();
  const bool locates = a == geometry::Algorithm::A1A || a == geometry::Algorithm::A1B;
  rb.phase = locates ? RobotPhase::Locating : RobotPhase::Seeking;
  if (a == geometry::Algorithm::A1B)
    std::fill_n(s.labels.begin() + static_cast<std::ptrdiff_t>((r * 2 + 1) * words), words,
                Word{0});
  if (label) *label = robotName(r) + " arrives at " + geometry::toString(p);
}

}  // namespace

bool Swarm::step(State& s, std::size_t r, const Choice& choice, SwarmCounters* counters,
                 std::string* label) const {
  if (r >= s.robots.size() || complete(s)) return false;
  RobotState rb = s.robots[r];
  const std::size_t W = impl_->words;
  SwarmCounters delta;
  // `text` makes the label's text; it is called only when a label is wanted.
  const auto say = [&](const auto& text) {
    if (label) *label = robotName(r) + " " + text();
  };
  const auto commit = [&]() {
    s.robots[r] = rb;
    if (counters) {
      counters->steps += delta.steps;
      counters->blocksAttached += delta.blocksAttached;
      counters->messages += delta.messages;
      counters->lostRobots += delta.lostRobots;
      counters->misplaced += delta.misplaced;
      counters->failedAttachments += delta.failedAttachments;
      counters->corrections += delta.corrections;
      counters->lockConflicts += delta.lockConflicts;
      counters->displacedRobots += delta.displacedRobots;
    }
    return true;
  };
  const auto labelBit = [&](std::size_t which, std::size_t cell) -> Word& {
    return s.labels[(r * 2 + which) * W + (cell >> 6)];
  };
  const auto knows = [&](std::size_t cell) { return (labelBit(0, cell) >> (cell & 63)) & 1u; };

  switch (rb.phase) {
    case RobotPhase::Lost:
    case RobotPhase::Removed:
      return false;
    case RobotPhase::Away: {
      const std::vector<Pose> poses = arrivalPoses(s);
      if (poses.empty()) return false;
      arrive(*this, W, s, r, poses[choice.arrival % poses.size()], label);
      return true;  // an arrival counts nothing
    }
    case RobotPhase::Locating:
    case RobotPhase::Seeking:
      break;
  }

  const auto occ = [&](Cell c) { return occupied(s, c); };
  const Pose truePose = rb.pose();
  const Cell site = truePose.site;
  const int siteIndex = design_.indexOf(site);
  const int leftIndex = design_.indexOf(geometry::leftCell(truePose));
  const geometry::PerimeterMove move = geometry::nextMove(truePose, occ);
  const Pose movedTo = geometry::apply(truePose, move);
  // Wait semantics: a move onto a site that holds another robot waits. A right turn stays put.
  const bool moveBlocked = !options_.collisions.shareSites &&
                           move != geometry::PerimeterMove::TurnRight &&
                           robotAt(s, movedTo.site, r);
  // Moves the robot one perimeter step; the believed position follows, slipping by `slip`.
  const auto doMove = [&](bool slips) {
    rb.x = static_cast<std::int16_t>(movedTo.site.x);
    rb.y = static_cast<std::int16_t>(movedTo.site.y);
    rb.heading = movedTo.heading;
    if (slips && choice.slip != 0) {
      const Cell d = geometry::step(movedTo.heading);
      rb.dx = static_cast<std::int16_t>(rb.dx + choice.slip * d.x);
      rb.dy = static_cast<std::int16_t>(rb.dy + choice.slip * d.y);
    }
    ++delta.steps;
  };
  const std::string moveText = [&] {
    if (!label) return std::string();
    return (move == geometry::PerimeterMove::TurnRight ? std::string("turns right at ")
                                                       : std::string("moves to ")) +
           geometry::toString(movedTo);
  }();

  // ---- Establish-Position (Alg 1A, 1B) ----
  bool anchoredNow = false;
  if (rb.phase == RobotPhase::Locating) {
    if (algorithm_ == geometry::Algorithm::A1A) {
      if (truePose == *impl_->markerEdgePose) {
        rb.phase = RobotPhase::Seeking;  // it now knows its position and heading
        rb.dx = rb.dy = 0;
      }
    } else {  // 1B
      if (leftIndex >= 0 && knows(static_cast<std::size_t>(leftIndex))) {
        rb.phase = RobotPhase::Seeking;
        rb.dx = rb.dy = 0;
        anchoredNow = true;
      } else if (rb.counter >= outerContourOf(*this, impl_->serial, s).size()) {
        rb.phase = RobotPhase::Lost;
        ++delta.lostRobots;
        say([] { return "is lost: a full tour from its arrival passed no block it knows"; });
        return commit();
      }
    }
    if (rb.phase == RobotPhase::Locating) {
      if (moveBlocked) return false;
      if (algorithm_ == geometry::Algorithm::A1B && leftIndex >= 0) {
        labelBit(1, static_cast<std::size_t>(leftIndex)) |= Word{1} << (leftIndex & 63);
      }
      doMove(false);
      ++rb.counter;
      say([&] { return "locating, " + moveText; });
      return commit();
    }
  }

  // ---- attaching (shared by every algorithm) ----
  const CellSetView P{s.structure};
  // Who may attach at this site when other robots stand on it (share-sites). With
  // drop-on-robot anyone may (the others back off). Otherwise the attaching robot waits while a
  // robot that does not want this site stands on it (it is passing and leaves within three
  // steps); when every robot here wants it, the lowest id attaches and the others back off.
  // (Letting the others "yield" by walking on instead livelocks: at an inner corner a walker
  // turns on the spot and never leaves.)
  const auto wantsSite = [&](std::size_t q) {
    const RobotState& o = s.robots[q];
    // A Locating robot that establishes its position on its next step counts as Seeking.
    Cell oe{o.dx, o.dy};
    if (o.phase == RobotPhase::Locating) {
      const int ol = design_.indexOf(geometry::leftCell(o.pose()));
      const bool locates =
          algorithm_ == geometry::Algorithm::A1A
              ? o.pose() == *impl_->markerEdgePose
              : ol >= 0 &&
                    ((s.labels[q * 2 * W + (static_cast<std::size_t>(ol) >> 6)] >> (ol & 63)) & 1u);
      if (!locates) return false;
      oe = {0, 0};
    } else if (o.phase != RobotPhase::Seeking) {
      return false;
    }
    if (algorithm_ == geometry::Algorithm::A2) return true;  // the blocks answer for the site
    const verifier::Alg1Robot ob{{site + oe, o.heading}, o.seenRowStart};
    return verifier::alg1Step(ob, BeliefWorld{*this, s, oe}).attach;
  };
  const auto mayAttach = [&]() {
    if (options_.collisions.dropOnRobot) return true;
    for (std::size_t q = 0; q < s.robots.size(); ++q) {
      const RobotState& o = s.robots[q];
      if (q == r || !o.atStructure() || o.x != site.x || o.y != site.y) continue;
      if (q < r || !wantsSite(q)) return false;
    }
    return true;
  };
  // An Away robot in canonical form (nothing of its last trip kept), so that states differing
  // only in where an Away robot was are one state for the exhaustive verifier.
  const auto awayRobot = [&]() {
    RobotState a;
    a.phase = RobotPhase::Away;
    a.counter = static_cast<std::uint32_t>(options_.travelTicks);
    return a;
  };
  const auto attachHere = [&]() {
    if (occupied(s, site))
      throw std::logic_error(robotName(r) + " attaches at " + geometry::toString(site) +
                             ", which already holds a block");
    if (siteIndex >= 0) {
      const auto i = static_cast<std::size_t>(siteIndex);
      if (impl_->alg2) {
        std::vector<std::uint8_t> next(s.faces.size());
        impl_->alg2->attach(P, s.faces, i, next);
        s.faces.swap(next);
      }
      s.structure[i >> 6] |= Word{1} << (i & 63);
    } else {
      s.misplaced.insert(
          std::upper_bound(s.misplaced.begin(), s.misplaced.end(), site, geometry::rowMajorLess),
          site);
      ++delta.misplaced;
    }
    ++delta.blocksAttached;
    for (std::size_t q = 0; q < s.robots.size(); ++q) {
      RobotState& o = s.robots[q];
      if (q == r || !o.atStructure() || o.x != site.x || o.y != site.y) continue;
      // The robot under the block (drop-on-robot, or it wanted this site too and has a higher
      // id) backs off and comes back as if from a new trip, still holding its block.
      o = awayRobot();
      if (algorithm_ == geometry::Algorithm::A1B)  // its walk's temporary map is void
        std::fill_n(s.labels.begin() + static_cast<std::ptrdiff_t>((q * 2 + 1) * W), W, Word{0});
      ++delta.displacedRobots;
    }
    rb = awayRobot();
  };
  const std::string siteText = label ? geometry::toString(site) : std::string();

  // ---- Alg 2: ask the adjacent blocks ----
  if (algorithm_ == geometry::Algorithm::A2) {
    std::vector<Word> mask(W, 0);
    impl_->alg2->attachable(P, s.faces, CellSetRef{mask});
    const bool attachable =
        siteIndex >= 0 && CellSetView{mask}.test(static_cast<std::size_t>(siteIndex));
    // The row locks an attachment at `at` needs: one per adjacent block whose face toward it is
    // open (the attachment would start a new row or column there).
    struct Lock {
      Direction face;
      std::vector<std::size_t> path;
    };
    const auto locksAt = [&](Cell at) {
      std::vector<Lock> locks;
      for (Direction d : geometry::kDirections) {
        const int b = design_.indexOf(geometry::neighbour(at, d));
        if (b < 0 || !P.test(static_cast<std::size_t>(b))) continue;
        const Direction face = geometry::opposite(d);
        if (verifier::faceState(s.faces, static_cast<std::size_t>(b), face) !=
            verifier::FaceState::Open)
          continue;
        locks.push_back(
            {face, verifier::rowLockPath(design_, P, static_cast<std::size_t>(b), face)});
      }
      return locks;
    };
    const auto hops = [](const std::vector<Lock>& locks) {
      std::uint64_t n = 0;
      for (const Lock& l : locks) n += l.path.size() - 1;
      return n;
    };
    const auto attachWithMessages = [&](const std::vector<Lock>& locks) {
      delta.messages += hops(locks);  // the lock, sent down the row: open faces become closed
      for (Direction d : geometry::kDirections) {
        const Cell b = geometry::neighbour(site, d);
        if (!occupied(s, b)) continue;
        ++delta.messages;  // the new block gets the shape map and its coordinates from b
        const Direction face = geometry::opposite(d);
        for (Direction side : {geometry::leftOf(face), geometry::rightOf(face)})
          if (occupied(s, geometry::neighbour(b, side))) ++delta.messages;  // done -> corner
      }
      attachHere();
    };
    const auto walkOn = [&](const auto& why) {
      rb.requesting = false;
      if (!moveBlocked) doMove(false);
      say([&] { return why() + (moveBlocked ? std::string() : ", " + moveText); });
      return commit();
    };

    if (!attachable) {
      if (rb.requesting)
        return walkOn([&] { return "is refused at " + siteText + " (the row is closed now)"; });
      if (moveBlocked) return false;
      doMove(false);
      say([&] { return moveText; });
      return commit();
    }
    const std::vector<Lock> locks = locksAt(site);
    if (rb.requesting) {
      // Lowest id wins: a pending request by a lower-id robot locking the same run (same face
      // direction, a common block) refuses this one.
      for (std::size_t q = 0; q < r; ++q) {
        const RobotState& o = s.robots[q];
        if (o.phase != RobotPhase::Seeking || !o.requesting) continue;
        for (const Lock& theirs : locksAt({o.x, o.y}))
          for (const Lock& mine : locks)
            if (theirs.face == mine.face &&
                std::find_first_of(mine.path.begin(), mine.path.end(), theirs.path.begin(),
                                   theirs.path.end()) != mine.path.end()) {
              ++delta.lockConflicts;
              return walkOn([&] {
                return "is refused the row lock at " + siteText + " (" + robotName(q) +
                       " asked for the same row and has the lower id)";
              });
            }
      }
    }
    if (rb.requesting || locks.empty()) {
      if (!mayAttach()) return false;  // waits for the robots standing here
      if (choice.dropFails) {
        ++delta.failedAttachments;
        rb.requesting = false;
        say([&] { return "fails to attach at " + siteText + " (keeps its block)"; });
        return commit();
      }
      attachWithMessages(locks);
      say([&] { return "attaches at " + siteText; });
      return commit();
    }
    // An open face: request the row lock. The request travels along the run and the
    // confirmations come back while the robot waits this one step.
    rb.requesting = true;
    delta.messages += 2 * hops(locks);
    say([&] { return "requests the row lock at " + siteText; });
    return commit();
  }

  // ---- Alg 1 lines 5-13 in the believed frame ----
  // 1B reads the position from a known label on its left, 1C from any block (they hold their
  // coordinates); then 1B learns the label it passes.
  const bool reads = algorithm_ == geometry::Algorithm::A1C ||
                     (algorithm_ == geometry::Algorithm::A1B && leftIndex >= 0 &&
                      (anchoredNow || knows(static_cast<std::size_t>(leftIndex))));
  if (reads && (rb.dx != 0 || rb.dy != 0)) {
    rb.dx = rb.dy = 0;
    ++delta.corrections;
  }
  const Cell error{rb.dx, rb.dy};
  const verifier::Alg1Robot belief{{site + error, rb.heading}, rb.seenRowStart};
  verifier::Alg1Step decision = verifier::alg1Step(belief, BeliefWorld{*this, s, error});

  const auto learn = [&]() {  // 1B: fill in the label map (on commit only)
    if (algorithm_ != geometry::Algorithm::A1B) return;
    Word* known = &s.labels[r * 2 * W];
    Word* temp = known + W;
    if (anchoredNow)
      for (std::size_t w = 0; w < W; ++w) {
        known[w] |= temp[w];
        temp[w] = 0;
      }
    for (int c : {leftIndex, decision.attach ? siteIndex : -1})
      if (c >= 0) known[c >> 6] |= Word{1} << (c & 63);
  };

  if (decision.attach) {
    if (!mayAttach()) return false;  // waits for the robots standing here
    if (choice.dropFails) {
      ++delta.failedAttachments;
      decision.attach = false;  // learn() must not record the site
      learn();
      say([&] { return "fails to attach at " + siteText + " (keeps its block)"; });
      return commit();
    }
    learn();
    attachHere();
    say([&] {
      return "attaches at " + siteText + (siteIndex < 0 ? " (outside the design: misplaced)" : "");
    });
    return commit();
  }
  if (moveBlocked) return false;
  learn();
  rb.seenRowStart = decision.next.seenRowStart;
  doMove(true);
  say([&] { return (anchoredNow ? "recognises a known label, " : "") + moveText; });
  return commit();
}

}  // namespace cairn::planner

namespace cairn::planner {

void Swarm::successors(const State& s, std::size_t r, std::vector<Successor>& out,
                       bool withLabels) const {
  if (r >= s.robots.size()) return;
  if (s.robots[r].phase == RobotPhase::Away) {
    // One choice per arrival pose, the poses computed once (step() would compute them per
    // choice). Empty when the structure is complete, as step() would refuse then.
    const std::vector<Pose> poses = arrivalPoses(s);
    for (const Pose& p : poses) {
      Successor next{s, {}};
      arrive(*this, impl_->words, next.state, r, p, withLabels ? &next.label : nullptr);
      out.push_back(std::move(next));
    }
    return;
  }
  Successor next{s, {}};
  if (step(next.state, r, Choice{}, nullptr, withLabels ? &next.label : nullptr))
    out.push_back(std::move(next));
}

std::size_t Swarm::permittedSites(const State& s) const {
  std::vector<Word> mask(impl_->words, 0);
  const CellSetView p{s.structure};
  if (impl_->alg2) {
    impl_->alg2->attachable(p, s.faces, CellSetRef{mask});
    return CellSetView{mask}.count();
  }
  if (algorithm_ != geometry::Algorithm::A1A) {
    impl_->alg1Any->attachable(p, {}, CellSetRef{mask});
    return CellSetView{mask}.count();
  }
  impl_->alg1Marker->attachable(p, {}, CellSetRef{mask});
  // 1A: plus the site each Seeking robot that counts right would attach at from where it is.
  // The true world, misplaced blocks included: a robot's pose is a perimeter pose of it.
  const BeliefWorld world{*this, s, {0, 0}};
  const CellSetRef sites{mask};
  for (const RobotState& o : s.robots) {
    if (o.phase != RobotPhase::Seeking || o.dx != 0 || o.dy != 0) continue;
    const verifier::Alg1Run run = verifier::runAlg1({o.pose(), o.seenRowStart}, world);
    if (run.attachedAt) {
      const int i = design_.indexOf(run.attachedAt->site);
      if (i >= 0) sites.set(static_cast<std::size_t>(i));
    }
  }
  return CellSetView{mask}.count();
}

bool Swarm::anySitePermitted(const State& s) const {
  if (complete(s)) return false;
  std::vector<Word> mask(impl_->words, 0);
  const CellSetView p{s.structure};
  if (impl_->alg2) {
    for (const RobotState& o : s.robots)
      if (o.phase == RobotPhase::Seeking && o.requesting) return true;
    impl_->alg2->attachable(p, s.faces, CellSetRef{mask});
  } else {
    impl_->alg1Any->attachable(p, {}, CellSetRef{mask});
  }
  return CellSetView{mask}.count() > 0;
}

SwarmView Swarm::view(const State& s) const {
  SwarmView v;
  v.design = &design_;
  v.blocks = structure(s);
  if (impl_->alg2)
    for (Cell c : v.blocks) {
      std::array<std::uint8_t, 4> f{};
      const int i = design_.indexOf(c);
      if (i >= 0)
        for (Direction d : geometry::kDirections)
          f[static_cast<int>(d)] = static_cast<std::uint8_t>(
              verifier::faceState(s.faces, static_cast<std::size_t>(i), d));
      v.faces.push_back(f);
    }
  for (std::size_t r = 0; r < s.robots.size(); ++r) {
    const RobotState& o = s.robots[r];
    if (!o.atStructure() && o.phase != RobotPhase::Lost) continue;
    v.robots.push_back(
        {static_cast<int>(r), {o.x, o.y}, o.heading, true, o.phase == RobotPhase::Lost});
  }
  v.caption = std::string(geometry::toString(algorithm_)) + ", " + std::to_string(blocks(s)) +
              " of " + std::to_string(design_.size()) + " blocks";
  return v;
}

}  // namespace cairn::planner
