// Alg 1B: robots start anywhere on the perimeter and establish their position from a block whose
// label they know (at first only the marker's); on the way they learn the labels of the blocks
// they pass. A robot that walks a full tour of the outer contour without passing a known label is
// lost and stops for good.
//
// Robot memory (Swarm::State::robotMemory): per robot two bit sets of Swarm::words() words, the label
// map (blocks whose position it knows) then the temporary map of the current Locating walk, which
// joins the label map once the robot has anchored itself.

#include <algorithm>
#include <optional>

#include "planner/protocols/Alg1Protocol.h"

namespace cairn::planner {
namespace {

using verifier::Word;

class Alg1Labels final : public Alg1Protocol, public ProtocolMemory, public ProtocolStateCoding {
 public:
  explicit Alg1Labels(const Swarm& swarm)
      : Alg1Protocol(swarm, "1B"),
        words_(swarm.words()),
        cells_(swarm.design().size()),
        marker_(swarm.design().indexOf({0, 0})),
        enclosable_(std::ranges::all_of(geometry::kDirections, [&](geometry::Direction d) {
          return swarm.design().contains(geometry::neighbour({0, 0}, d));
        })) {}

  void initialize(Swarm::State& s) const override {
    s.robotMemory.assign(s.robots.size() * 2 * words_, 0);
    for (std::size_t r = 0; r < s.robots.size(); ++r) set(labelMap(s, r), marker_);
  }

  bool locatesOnArrival() const override { return true; }

  const ProtocolMemory* memory() const override { return this; }
  const ProtocolStateCoding* stateCoding() const override { return this; }

  // The stored form of the maps: each word at the width of a design cell set (compact), or 64.
  bool fitsCompact(const Swarm::State& s) const override {
    if (s.robotMemory.size() != s.robots.size() * 2 * words_) return false;
    for (std::size_t j = 0; j < s.robotMemory.size(); ++j) {
      const unsigned bits = cellSetWordBits(cells_, j % words_, true);
      if (bits < 64 && (s.robotMemory[j] >> bits) != 0) return false;
    }
    return true;
  }
  void encodeShared(const Swarm::State&, BitWriter&, bool) const override {}
  void decodeShared(BitReader&, Swarm::State& s, bool) const override {
    s.blockState.clear();
    s.robotMemory.assign(s.robots.size() * 2 * words_, 0);
  }
  void encodeRobot(const Swarm::State& s, std::size_t r, BitWriter& out,
                   bool compact) const override {
    const Word* m = &s.robotMemory[r * 2 * words_];
    for (std::size_t j = 0; j < 2 * words_; ++j)
      out.put(m[j], cellSetWordBits(cells_, j % words_, compact));
  }
  void decodeRobot(BitReader& in, Swarm::State& s, std::size_t r, bool compact) const override {
    Word* m = labelMap(s, r);
    for (std::size_t j = 0; j < 2 * words_; ++j)
      m[j] = in.get(cellSetWordBits(cells_, j % words_, compact));
  }
  bool robotLess(const Swarm::State& s, std::size_t a, std::size_t b) const override {
    const Word* p = &s.robotMemory[a * 2 * words_];
    const Word* q = &s.robotMemory[b * 2 * words_];
    return std::lexicographical_compare(p, p + 2 * words_, q, q + 2 * words_);
  }

  // The robot that wins a shared site learns its label and the others do not, so who wins (the
  // lowest id) matters; robots never share a site they both attach at under `wait`, and under
  // drop-on-robot or first-wins anyone may attach.
  std::string robotIdsMatter(const SwarmOptions& options) const override {
    const CollisionSemantics& c = options.collisions;
    if (!c.shareSites || c.dropOnRobot || c.firstWins) return {};
    return "1B robots that share a site they all want leave it in id order, and only the "
           "winner learns the new block's label (first-wins ties let whoever acts first win)";
  }

  void startWalk(Swarm::State& s, std::size_t r) const override {
    std::fill_n(walkMap(s, r), words_, Word{0});
  }

  std::optional<bool> locate(RobotStep& step) const override {
    RobotState& rb = step.robot;
    if (step.leftIndex >= 0 && knows(step.state, step.r, step.leftIndex)) {
      rb.phase = RobotPhase::Seeking;
      rb.dx = rb.dy = 0;
      step.locatedNow = true;
      return std::nullopt;
    }
    if (walkedFullTour(step.state, step.r)) {
      rb.phase = RobotPhase::Lost;
      ++step.counted.lostRobots;
      step.say([] { return "is lost: a full tour from its arrival passed no block it knows"; });
      return step.commit();
    }
    if (step.moveBlocked) return false;
    if (step.leftIndex >= 0) set(walkMap(step.state, step.r), step.leftIndex);
    step.walk(false);
    ++rb.counter;
    step.say([&] { return "locating, " + step.walkText(); });
    return step.commit();
  }

  bool locatesNext(const Swarm::State& s, std::size_t q) const override {
    const int left = leftIndexOf(s, q);
    return left >= 0 && knows(s, q, left);
  }

  // Once the marker is enclosed, the summary is the block attached last, in the label map of
  // the robot that attached it: that robot knows it, and it lies on the outer contour (its
  // robot stood beside it), so that robot can always find its position again, as the paper
  // argues no robot can be lost for good. A marker with a face on the design's boundary is
  // never enclosed, and the summary is none.
  //
  // A Locating robot's count of moves is kept as a lower bound on its slack: the contour's
  // length, less the count, less the moves from its pose to the first block the abstract state
  // says it knows (the marker, or the summary's block). Its own moves leave the slack as it is
  // (the count and the distance change by one each), an arrival fixes it (the count is 0), and
  // only a new block changes it, by what it changes the length and the distance. The robot is
  // lost only where the slack is at most minus the distance, so the adversary is asked whether
  // it is only where the bound allows it. A bound above kSlackCap is lowered to it (still a
  // lower bound): the states of three robots' counts at every pose are what multiplied the
  // abstract states, and a robot far from being lost needs no more than that.
  void summarizeMemory(const Swarm::State& before, std::size_t actor,
                       Swarm::State& after) const override {
    summarizeLabels(before, actor, after);
    const bool changed = before.structure != after.structure;
    for (std::size_t r = 0; r < after.robots.size(); ++r) {
      RobotState& o = after.robots[r];
      if (o.phase != RobotPhase::Locating) continue;
      std::optional<int> slack;
      if (before.robots[r].phase == RobotPhase::Locating) {  // the same walk
        slack = slackOf(before.robots[r]);
        if (slack && changed) {
          const int from = knownDistance(before, r), to = knownDistance(after, r);
          if (from < 0 || to < 0)
            slack.reset();
          else
            *slack += contourLength(after) - contourLength(before) - (to - from);
        }
      } else if (const int d = knownDistance(after, r); d >= 0) {  // arrived, counting from 0
        slack = contourLength(after) - d;
      }
      setSlack(o, slack);
    }
  }

  // Does a Locating robot know the block on its left (the marker it always knows, and the
  // summary's robot its block; a Seeking robot reads its map only to correct a miscount, which
  // the exhaustive successors never make)? And, where its slack allows, has its walk reached a
  // full tour?
  void memoryQuestions(const Swarm::State& s, std::vector<MemoryQuestion>& out) const override {
    for (std::size_t r = 0; r < s.robots.size(); ++r) {
      if (s.robots[r].phase != RobotPhase::Locating) continue;
      const int left = leftIndexOf(s, r);
      if (summaryKnows(s, r, left)) continue;
      if (left >= 0)
        out.push_back({r, true, kKnows, "knows the block on its left",
                       "does not know the block on its left"});
      if (mayBeLost(s, r))
        out.push_back({r, false, kToured, "has walked a full tour", "has not walked a full tour"});
    }
  }

  void assumeMemory(Swarm::State& s, const std::vector<MemoryQuestion>& questions,
                    std::uint32_t answers) const override {
    s.robotMemory.resize(s.robots.size() * 2 * words_, 0);
    for (std::size_t r = 0; r < s.robots.size(); ++r) {
      if (s.robots[r].phase != RobotPhase::Lost) set(labelMap(s, r), marker_);
      if (s.robots[r].phase == RobotPhase::Locating) s.robots[r].counter = 0;
    }
    for (std::size_t i = 0; i < questions.size(); ++i) {
      if (!(answers >> i & 1u)) continue;
      const std::size_t r = questions[i].robot;
      if (questions[i].kind == kKnows)
        set(labelMap(s, r), leftIndexOf(s, r));
      else
        s.robots[r].counter = static_cast<std::uint32_t>(contourLength(s));
    }
  }

  std::uint32_t memoryAnswers(const Swarm::State& s,
                              const std::vector<MemoryQuestion>& questions) const override {
    std::uint32_t answers = 0;
    for (std::size_t i = 0; i < questions.size(); ++i) {
      const std::size_t r = questions[i].robot;
      const bool yes = questions[i].kind == kKnows ? locatesNext(s, r) : walkedFullTour(s, r);
      if (yes) answers |= 1u << i;
    }
    return answers;
  }

  // Memory forgotten, the winner of a shared site and the robots that back off end alike, at
  // the cache, as under 1A and 1C.
  std::string robotIdsMatterWithoutMemory(const SwarmOptions& options) const override {
    return Alg1Protocol::robotIdsMatter(options);
  }

  // A Lost robot's maps and an Away robot's walk map are never read again (an arrival clears the
  // walk map).
  void canonicalize(Swarm::State& s, std::size_t r) const override {
    const bool lost = s.robots[r].phase == RobotPhase::Lost;
    std::fill(lost ? labelMap(s, r) : walkMap(s, r), walkMap(s, r) + words_, Word{0});
  }

 protected:
  // A known label on its left gives the robot its position.
  bool readsPosition(const RobotStep& step) const override {
    return step.leftIndex >= 0 && (step.locatedNow || knows(step.state, step.r, step.leftIndex));
  }

  // Having anchored itself, the robot knows the labels of its walk; it learns the one on its left
  // and that of the block it attaches.
  void remember(RobotStep& step, bool attached) const override {
    Word* known = labelMap(step.state, step.r);
    Word* walk = walkMap(step.state, step.r);
    if (step.locatedNow)
      for (std::size_t w = 0; w < words_; ++w) {
        known[w] |= walk[w];
        walk[w] = 0;
      }
    for (int c : {step.leftIndex, attached ? step.siteIndex : -1})
      if (c >= 0) set(known, c);
  }

 private:
  Word* labelMap(Swarm::State& s, std::size_t r) const { return &s.robotMemory[r * 2 * words_]; }
  Word* walkMap(Swarm::State& s, std::size_t r) const { return labelMap(s, r) + words_; }
  bool knows(const Swarm::State& s, std::size_t r, int cell) const {
    const auto c = static_cast<std::size_t>(cell);
    return (s.robotMemory[r * 2 * words_ + (c >> 6)] >> (c & 63)) & 1u;
  }
  bool markerEnclosed(const Swarm::State& s) const {
    return std::ranges::all_of(geometry::kDirections, [&](geometry::Direction d) {
      return swarm_.occupied(s, geometry::neighbour({0, 0}, d));
    });
  }
  void summarizeLabels(const Swarm::State& before, std::size_t actor, Swarm::State& after) const {
    std::fill(after.robotMemory.begin(), after.robotMemory.end(), Word{0});
    if (!enclosable_) return;
    for (std::size_t w = 0; w < words_; ++w)
      if (const Word added = after.structure[w] & ~before.structure[w]; added != 0) {
        // Kept only once the marker's four neighbours are blocks: before, robots find the
        // marker, and a summary would only multiply the states.
        if (markerEnclosed(after)) labelMap(after, actor)[w] = added;
        return;
      }
    for (std::size_t r = 0; r < after.robots.size(); ++r)
      if (after.robots[r].phase != RobotPhase::Lost)
        std::copy_n(&before.robotMemory[r * 2 * words_], words_, labelMap(after, r));
  }
  // Whether robot r's count of Locating moves has reached the outer contour's length.
  bool walkedFullTour(const Swarm::State& s, std::size_t r) const {
    return s.robots[r].counter >= swarm_.outerContour(s).size();
  }
  // Whether the abstract state says robot r knows design cell `cell` (-1: none): the marker,
  // which every robot knows, or the summary's block.
  bool summaryKnows(const Swarm::State& s, std::size_t r, int cell) const {
    return cell >= 0 && (cell == marker_ || knows(s, r, cell));
  }
  int contourLength(const Swarm::State& s) const {
    return static_cast<int>(swarm_.outerContour(s).size());
  }
  // The moves robot r makes from its pose until a block the abstract state says it knows is on
  // its left, or -1 when its walk never passes one.
  int knownDistance(const Swarm::State& s, std::size_t r) const {
    geometry::Pose p = s.robots[r].pose();
    const auto occupied = [&](geometry::Cell c) { return swarm_.occupied(s, c); };
    const int limit = 2 * contourLength(s) + 4;
    for (int moves = 0; moves <= limit; ++moves) {
      const int left = swarm_.design().indexOf(geometry::leftCell(p));
      if (summaryKnows(s, r, left)) return moves;
      p = geometry::apply(p, geometry::nextMove(p, occupied));
    }
    return -1;
  }
  bool mayBeLost(const Swarm::State& s, std::size_t r) const {
    const std::optional<int> slack = slackOf(s.robots[r]);
    const int d = slack ? knownDistance(s, r) : -1;
    return d < 0 || *slack + d <= 0;
  }
  // The slack's lower bound in a Locating robot's counter: 0 none known, else slack - floor + 1.
  std::optional<int> slackOf(const RobotState& o) const {
    if (o.counter == 0) return std::nullopt;
    return static_cast<int>(o.counter) - 1 + kSlackFloor;
  }
  void setSlack(RobotState& o, std::optional<int> slack) const {
    o.counter = !slack || *slack < kSlackFloor
                    ? 0
                    : static_cast<std::uint32_t>(std::min(*slack, kSlackCap) - kSlackFloor + 1);
  }
  int leftIndexOf(const Swarm::State& s, std::size_t r) const {
    return swarm_.design().indexOf(geometry::leftCell(s.robots[r].pose()));
  }
  static void set(Word* map, int cell) {
    map[static_cast<std::size_t>(cell) >> 6] |= Word{1} << (cell & 63);
  }

  static constexpr std::uint8_t kKnows = 0, kToured = 1;
  // Slacks kept apart: from kSlackFloor (below it, none known) to kSlackCap (and above). Both
  // 1 make the bound one bit, "at least 1" or none known: every arrival has it (the block it
  // counts to lies ahead on the contour), which is what keeps the robot that attached last
  // from being lost. Finer bounds told more states apart than they saved questions where the
  // marker can be enclosed: 7,126,585 abstract states with cap 3 and floor -3 on the
  // centre-marker 3 x 3 square with 3 robots, 3,487,441 with the bit (but 733,156 against
  // 814,688 on the 3 x 3 square whose marker has a face on the boundary).
  static constexpr int kSlackCap = 1, kSlackFloor = 1;
  std::size_t words_;
  std::size_t cells_;
  int marker_;
  bool enclosable_;  // the marker has no face on the design's boundary
};

}  // namespace

RobotAlgorithmInfo alg1LabelsAlgorithm() {
  RobotAlgorithmInfo info;
  info.name = "1B";
  info.description = "Alg 1, robots start anywhere and locate themselves from labels they know";
  info.source = "Section IV-B, Alg. 1 (1B)";
  info.markerRules = geometry::Algorithm::A1B;
  info.paper = true;
  info.livenessArgued = true;  // through the robot that attached the last block (docs/robots-any.md)
  info.make = [](const Swarm& swarm) -> std::unique_ptr<RobotProtocol> {
    return std::make_unique<Alg1Labels>(swarm);
  };
  return info;
}

}  // namespace cairn::planner
