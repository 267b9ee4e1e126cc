// Alg 1B: robots start anywhere on the perimeter and establish their position from a block whose
// label they know (at first only the marker's); on the way they learn the labels of the blocks
// they pass. A robot that walks a full tour of the outer contour without passing a known label is
// lost and stops for good.
//
// Robot memory (Swarm::State::labels): per robot two bit sets of Swarm::words() words, the label
// map (blocks whose position it knows) then the temporary map of the current Locating walk, which
// joins the label map once the robot has anchored itself.

#include <algorithm>

#include "planner/protocols/Alg1Protocol.h"

namespace cairn::planner {
namespace {

using verifier::Word;

class Alg1Labels final : public Alg1Protocol {
 public:
  explicit Alg1Labels(const Swarm& swarm)
      : Alg1Protocol(swarm, "1B"),
        words_(swarm.words()),
        marker_(swarm.design().indexOf({0, 0})),
        enclosable_(std::ranges::all_of(geometry::kDirections, [&](geometry::Direction d) {
          return swarm.design().contains(geometry::neighbour({0, 0}, d));
        })) {}

  void initialize(Swarm::State& s) const override {
    s.labels.assign(s.robots.size() * 2 * words_, 0);
    for (std::size_t r = 0; r < s.robots.size(); ++r) set(labelMap(s, r), marker_);
  }

  bool locatesOnArrival() const override { return true; }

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
    if (rb.counter >= swarm_.outerContour(step.state).size()) {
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
  void summarizeMemory(const Swarm::State& before, std::size_t actor,
                       Swarm::State& after) const override {
    std::fill(after.labels.begin(), after.labels.end(), Word{0});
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
        std::copy_n(&before.labels[r * 2 * words_], words_, labelMap(after, r));
  }

  // The one question: does a Locating robot know the block on its left? (The marker it always
  // knows, and the summary's robot its block; a Seeking robot reads its map only to correct a
  // miscount, which the exhaustive successors never make.)
  void memoryQuestions(const Swarm::State& s, std::vector<std::size_t>& robots) const override {
    for (std::size_t r = 0; r < s.robots.size(); ++r) {
      const int left = leftIndexOf(s, r);
      if (s.robots[r].phase == RobotPhase::Locating && left >= 0 && left != marker_ &&
          !knows(s, r, left))
        robots.push_back(r);
    }
  }

  void assumeMemory(Swarm::State& s, const std::vector<std::size_t>& robots,
                    std::uint32_t answers) const override {
    s.labels.resize(s.robots.size() * 2 * words_, 0);
    for (std::size_t r = 0; r < s.robots.size(); ++r)
      if (s.robots[r].phase != RobotPhase::Lost) set(labelMap(s, r), marker_);
    for (std::size_t i = 0; i < robots.size(); ++i)
      if (answers >> i & 1u) set(labelMap(s, robots[i]), leftIndexOf(s, robots[i]));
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
    return step.leftIndex >= 0 &&
           (step.locatedNow || knows(step.state, step.r, step.leftIndex));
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
  Word* labelMap(Swarm::State& s, std::size_t r) const { return &s.labels[r * 2 * words_]; }
  Word* walkMap(Swarm::State& s, std::size_t r) const { return labelMap(s, r) + words_; }
  bool knows(const Swarm::State& s, std::size_t r, int cell) const {
    const auto c = static_cast<std::size_t>(cell);
    return (s.labels[r * 2 * words_ + (c >> 6)] >> (c & 63)) & 1u;
  }
  bool markerEnclosed(const Swarm::State& s) const {
    return std::ranges::all_of(geometry::kDirections, [&](geometry::Direction d) {
      return swarm_.occupied(s, geometry::neighbour({0, 0}, d));
    });
  }
  int leftIndexOf(const Swarm::State& s, std::size_t r) const {
    return swarm_.design().indexOf(geometry::leftCell(s.robots[r].pose()));
  }
  static void set(Word* map, int cell) {
    map[static_cast<std::size_t>(cell) >> 6] |= Word{1} << (cell & 63);
  }

  std::size_t words_;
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
  info.make = [](const Swarm& swarm) -> std::unique_ptr<RobotProtocol> {
    return std::make_unique<Alg1Labels>(swarm);
  };
  return info;
}

}  // namespace cairn::planner
