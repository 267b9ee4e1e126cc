#include "planner/Swarm.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cassert>
#include <optional>
#include <stdexcept>

#include "geometry/EnumNames.h"
#include "planner/RobotAlgorithms.h"
#include "planner/protocols/RobotProtocol.h"

namespace cairn::planner {

using geometry::Cell;
using geometry::Direction;
using geometry::Pose;
using verifier::CellSetView;
using verifier::Word;

std::string_view toString(RobotPhase p) {
  static constexpr geometry::EnumNames<RobotPhase, 5> kNames(
      {"away", "locating", "seeking", "lost", "removed"});
  return kNames[p];
}

namespace {

std::string robotName(std::size_t r) { return "robot " + std::to_string(r); }

std::atomic<std::uint64_t> nextSwarmSerial{1};
}  // namespace

SwarmCounters& SwarmCounters::operator+=(const SwarmCounters& o) {
  steps += o.steps;
  blocksAttached += o.blocksAttached;
  messages += o.messages;
  lostRobots += o.lostRobots;
  misplaced += o.misplaced;
  failedAttachments += o.failedAttachments;
  corrections += o.corrections;
  lockConflicts += o.lockConflicts;
  displacedRobots += o.displacedRobots;
  return *this;
}

Swarm::Swarm(const geometry::ShapeMap& design, geometry::Algorithm algorithm, int robots,
             SwarmOptions options)
    : Swarm(design, robotAlgorithm(algorithm), robots, options) {}

Swarm::Swarm(const geometry::ShapeMap& design, const RobotAlgorithmInfo& algorithm, int robots,
             SwarmOptions options)
    : design_(design),
      info_(&algorithm),
      robots_(robots < 0 ? 0 : static_cast<std::size_t>(robots)),
      options_(options) {
  if (design_.empty()) throw std::invalid_argument("swarm: empty design");
  if (robots < 1) throw std::invalid_argument("swarm: at least one robot is needed");
  if (options_.travelTicks < 1) throw std::invalid_argument("swarm: travel ticks must be >= 1");
  words_ = verifier::wordsFor(design_.size());
  markerIndex_ = static_cast<std::size_t>(design_.indexOf({0, 0}));
  makeProtocol();
}

// The protocol keeps a reference to its swarm, and may keep rule sets made for the swarm's
// design, so a moved swarm cannot take over the old protocol: it makes its own, as the
// constructor did (the registry's make() depends on nothing but the swarm). The serial is new
// too, so that no contour cached for the old object is taken for this one.
Swarm::Swarm(Swarm&& other)
    : design_(std::move(other.design_)),
      info_(other.info_),
      robots_(other.robots_),
      options_(std::move(other.options_)),
      words_(other.words_),
      markerIndex_(other.markerIndex_) {
  makeProtocol();
}

Swarm::~Swarm() = default;

void Swarm::makeProtocol() {
  serial_ = nextSwarmSerial.fetch_add(1, std::memory_order_relaxed);
  protocol_ = info_->make(*this);
  stateCoding_ = protocol_->stateCoding();
  if (!stateCoding_) {
    stateCoding_ = &noProtocolStateCoding();
    const State s0 = initial();
    if (!s0.blockState.empty() || !s0.robotMemory.empty())
      throw std::logic_error("swarm: algorithm " + info_->name +
                             " keeps protocol state but gives no coding for it");
  }
}

geometry::Algorithm Swarm::algorithm() const { return info_->markerRules; }

std::string Swarm::protocolName() const { return protocol_->protocolName(); }

RobotState Swarm::awayRobot() const {
  RobotState a;
  a.phase = RobotPhase::Away;
  a.counter = static_cast<std::uint32_t>(options_.travelTicks);
  return a;
}

Swarm::State Swarm::initial() const {
  State s;
  s.structure.assign(words_, 0);
  s.structure[markerIndex_ >> 6] |= Word{1} << (markerIndex_ & 63);
  s.robots.assign(robots_, RobotState{});
  for (RobotState& r : s.robots) r.counter = static_cast<std::uint32_t>(options_.travelTicks);
  protocol_->initialize(s);
  return s;
}

void Swarm::encode(const State& s, std::vector<std::uint8_t>& out) const {
  // Little-endian fields, written through a pointer into space sized once (the verifier encodes
  // every successor; byte-wise push_back was a visible part of its time).
  const std::size_t start = out.size();
  out.resize(start + 8 * s.structure.size() + 4 + 8 * s.misplaced.size() + s.blockState.size() +
             14 * s.robots.size() + 8 * s.robotMemory.size());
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
  at = std::copy(s.blockState.begin(), s.blockState.end(), at);
  for (const RobotState& r : s.robots) {
    put(static_cast<std::uint8_t>(r.phase), 1);
    put(static_cast<std::uint8_t>(static_cast<unsigned>(r.heading) | (r.flags << 2u)), 1);
    put(static_cast<std::uint16_t>(r.x), 2);
    put(static_cast<std::uint16_t>(r.y), 2);
    put(static_cast<std::uint16_t>(r.dx), 2);
    put(static_cast<std::uint16_t>(r.dy), 2);
    put(r.counter, 4);
  }
  for (Word w : s.robotMemory) put(w, 8);
  assert(at == out.data() + out.size());
}

bool Swarm::occupied(const State& s, Cell c) const {
  const int i = design_.indexOf(c);
  if (i >= 0) return CellSetView{s.structure}.test(static_cast<std::size_t>(i));
  return !s.misplaced.empty() &&
         std::binary_search(s.misplaced.begin(), s.misplaced.end(), c, geometry::rowMajorLess);
}

bool Swarm::complete(const State& s) const {
  return s.misplaced.empty() && CellSetView{s.structure}.count() == design_.size();
}

std::size_t Swarm::blocks(const State& s) const {
  return CellSetView{s.structure}.count() + s.misplaced.size();
}

std::vector<Cell> Swarm::structure(const State& s) const {
  std::vector<Cell> out;
  const CellSetView p{s.structure};
  for (std::size_t i = 0; i < design_.size(); ++i)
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

const std::vector<Pose>& Swarm::outerContour(const State& s) const {
  return outerContourOf(*this, serial_, s);
}

std::vector<Pose> Swarm::arrivalPoses(const State& s) const {
  if (complete(s)) return {};
  const std::vector<Pose>& poses = outerContour(s);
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

void Swarm::canonicalize(State& s) const {
  for (std::size_t r = 0; r < s.robots.size(); ++r) {
    RobotState& o = s.robots[r];
    const bool away = o.phase == RobotPhase::Away;
    const bool lost = o.phase == RobotPhase::Lost;
    // An arrival overwrites an Away robot's pose, flags, error and counter; a Lost robot never
    // acts again and is not at the structure.
    if (away || lost) o = RobotState{o.phase};
    // The counter is read only while Locating.
    if (o.phase == RobotPhase::Seeking) o.counter = 0;
    if (away || lost) stateCoding_->canonicalize(s, r);
  }
}

// ---------------------------------------------------------------------------------------------
// The step. Everything is decided on copies first; `s` is written only when the robot acts, so
// "cannot act" leaves the state untouched.

namespace {

// The arrival of Away robot r at pose p (one of arrivalPoses(s)): the Away case of step(), shared
// with successors(), which computes the arrival poses once for all its choices. Counts nothing.
void arrive(const Swarm& swarm, Swarm::State& s, std::size_t r, Pose p, std::string* label) {
  RobotState& rb = s.robots[r];
  rb.x = static_cast<std::int16_t>(p.site.x);
  rb.y = static_cast<std::int16_t>(p.site.y);
  rb.heading = p.heading;
  rb.flags = 0;
  rb.dx = rb.dy = 0;
  rb.counter = 0;
  rb.phase = swarm.protocol().locatesOnArrival() ? RobotPhase::Locating : RobotPhase::Seeking;
  swarm.protocol().startWalk(s, r);
  if (label) *label = robotName(r) + " arrives at " + geometry::toString(p);
}

}  // namespace

RobotStep::RobotStep(const Swarm& swarm_, Swarm::State& state_, std::size_t r_,
                     const Swarm::Choice& choice_, std::string* label)
    : swarm(swarm_),
      state(state_),
      r(r_),
      choice(choice_),
      robot(state_.robots[r_]),
      pose(robot.pose()),
      site(pose.site),
      siteIndex(swarm_.design().indexOf(site)),
      leftIndex(swarm_.design().indexOf(geometry::leftCell(pose))),
      move(geometry::nextMove(pose, [this](Cell c) { return swarm.occupied(state, c); })),
      movedTo(geometry::apply(pose, move)),
      // Wait semantics: a move onto a site that holds another robot waits. A right turn stays put.
      moveBlocked(!swarm_.options().collisions.shareSites &&
                  move != geometry::PerimeterMove::TurnRight && robotAt(state_, movedTo.site, r_)),
      label_(label) {}

std::string RobotStep::robotPrefix() const { return robotName(r) + " "; }

void RobotStep::walk(bool slips) {
  robot.x = static_cast<std::int16_t>(movedTo.site.x);
  robot.y = static_cast<std::int16_t>(movedTo.site.y);
  robot.heading = movedTo.heading;
  if (slips && choice.slip != 0) {
    const Cell d = geometry::step(movedTo.heading);
    robot.dx = static_cast<std::int16_t>(robot.dx + choice.slip * d.x);
    robot.dy = static_cast<std::int16_t>(robot.dy + choice.slip * d.y);
  }
  ++counted.steps;
}

std::string RobotStep::walkText() const {
  return (move == geometry::PerimeterMove::TurnRight ? std::string("turns right at ")
                                                     : std::string("moves to ")) +
         geometry::toString(movedTo);
}

std::string RobotStep::siteText() const { return geometry::toString(site); }

// Who may attach at this site when other robots stand on it (share-sites). With drop-on-robot
// anyone may (the others back off). Otherwise the attaching robot waits while a robot that does
// not want this site stands on it (it is passing and leaves within three steps); when every robot
// here wants it, the lowest id attaches and the others back off (under first-wins whoever acts
// first does). (Letting the others "yield" by walking on instead livelocks: at an inner corner a
// walker turns on the spot and never leaves.)
bool RobotStep::mayAttach() const {
  if (swarm.options().collisions.dropOnRobot) return true;
  const RobotProtocol& protocol = swarm.protocol();
  for (std::size_t q = 0; q < state.robots.size(); ++q) {
    const RobotState& o = state.robots[q];
    if (q == r || !o.atStructure() || o.x != site.x || o.y != site.y) continue;
    if (q < r && !swarm.options().collisions.firstWins) return false;
    // A Locating robot that establishes its position on its next step counts as Seeking.
    Cell error{o.dx, o.dy};
    if (o.phase == RobotPhase::Locating) {
      if (!protocol.locatesNext(state, q)) return false;
      error = {0, 0};
    }
    if (!protocol.wantsSite(state, q, site, error)) return false;
  }
  return true;
}

void RobotStep::attach() {
  Swarm::State& s = state;
  if (swarm.occupied(s, site))
    throw std::logic_error(robotName(r) + " attaches at " + geometry::toString(site) +
                           ", which already holds a block");
  if (siteIndex >= 0) {
    const auto i = static_cast<std::size_t>(siteIndex);
    swarm.protocol().attached(s, CellSetView{s.structure}, i);
    s.structure[i >> 6] |= Word{1} << (i & 63);
  } else {
    s.misplaced.insert(
        std::upper_bound(s.misplaced.begin(), s.misplaced.end(), site, geometry::rowMajorLess),
        site);
    ++counted.misplaced;
  }
  ++counted.blocksAttached;
  for (std::size_t q = 0; q < s.robots.size(); ++q) {
    RobotState& o = s.robots[q];
    if (q == r || !o.atStructure() || o.x != site.x || o.y != site.y) continue;
    // The robot under the block (drop-on-robot, or it wanted this site too and has a higher id)
    // backs off and comes back as if from a new trip, still holding its block.
    o = swarm.awayRobot();
    swarm.protocol().startWalk(s, q);
    ++counted.displacedRobots;
  }
  // In canonical form, so that states differing only in where an Away robot was are one state
  // for the exhaustive verifier.
  robot = swarm.awayRobot();
}

bool RobotStep::commit() {
  state.robots[r] = robot;
  return true;
}

bool Swarm::step(State& s, std::size_t r, const Choice& choice, SwarmCounters* counters,
                 std::string* label) const {
  if (r >= s.robots.size() || complete(s)) return false;
  switch (s.robots[r].phase) {
    case RobotPhase::Lost:
    case RobotPhase::Removed:
      return false;
    case RobotPhase::Away: {
      const std::vector<Pose> poses = arrivalPoses(s);
      if (poses.empty()) return false;
      arrive(*this, s, r, poses[choice.arrival % poses.size()], label);
      return true;  // an arrival counts nothing
    }
    case RobotPhase::Locating:
    case RobotPhase::Seeking:
      break;
  }
  RobotStep step(*this, s, r, choice, label);
  bool acted = false;
  std::optional<bool> located;
  if (step.robot.phase == RobotPhase::Locating) located = protocol_->locate(step);
  acted = located ? *located : protocol_->seek(step);
  if (acted && counters) *counters += step.counted;
  return acted;
}

void Swarm::successors(const State& s, std::size_t r, std::vector<Successor>& out,
                       bool withLabels) const {
  if (r >= s.robots.size()) return;
  if (s.robots[r].phase == RobotPhase::Away) {
    // One choice per arrival pose, the poses computed once (step() would compute them per
    // choice). Empty when the structure is complete, as step() would refuse then.
    const std::vector<Pose> poses = arrivalPoses(s);
    for (const Pose& p : poses) {
      Successor next{s, {}};
      arrive(*this, next.state, r, p, withLabels ? &next.label : nullptr);
      out.push_back(std::move(next));
    }
    return;
  }
  Successor next{s, {}};
  if (step(next.state, r, Choice{}, nullptr, withLabels ? &next.label : nullptr))
    out.push_back(std::move(next));
}

std::size_t Swarm::permittedSites(const State& s) const { return protocol_->permittedSites(s); }

bool Swarm::anySitePermitted(const State& s) const {
  if (complete(s)) return false;
  return protocol_->anySitePermitted(s);
}

SwarmView Swarm::view(const State& s) const {
  SwarmView v;
  v.design = &design_;
  v.blocks = structure(s);
  if (const ProtocolDrawing* drawing = protocol_->drawing()) drawing->drawFaces(s, v);
  for (std::size_t r = 0; r < s.robots.size(); ++r) {
    const RobotState& o = s.robots[r];
    if (!o.atStructure() && o.phase != RobotPhase::Lost) continue;
    v.robots.push_back(
        {static_cast<int>(r), {o.x, o.y}, o.heading, true, o.phase == RobotPhase::Lost});
  }
  v.caption = info_->name + ", " + std::to_string(blocks(s)) + " of " +
              std::to_string(design_.size()) + " blocks";
  return v;
}

}  // namespace cairn::planner
