// The safety circuit of verifier/symbolic/Circuit.h against the C++ rule sets and properties: on
// every library design (up to 150 cells) and every encoded rule set, random partial structures
// and random reachable (P, protocol) states must give the same attachable sites, the same dead
// end and blocked bits, the same trapped answer (the region inputs are existential: checked with
// the unreachable set as witness, and by SAT in both directions on a sample), and for the
// protocol rule sets the same successor face states. Over 10^4 states in all; set
// CAIRN_CIRCUIT_SAMPLES (states per design and rule set, default 30) for a longer run.

#include <cadical.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <vector>

#include "tests/ShapeLibrary.h"
#include "verifier/DesignMasks.h"
#include "verifier/RuleSet.h"
#include "verifier/Violation.h"
#include "verifier/symbolic/Circuit.h"
#include "verifier/symbolic/Cnf.h"

using namespace cairn;
using namespace cairn::verifier;
using namespace cairn::verifier::symbolic;

namespace {

std::size_t samplesPerRun() {
  if (const char* s = std::getenv("CAIRN_CIRCUIT_SAMPLES")) return std::strtoul(s, nullptr, 10);
  return 30;
}

struct State {
  std::vector<bool> p;
  std::vector<std::uint8_t> protocol;
};

std::vector<Word> wordsOf(const std::vector<bool>& p, std::size_t words) {
  std::vector<Word> w(words, 0);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p[i]) w[i >> 6] |= Word{1} << (i & 63);
  return w;
}

// Whether the blocks of p are 4-connected.
bool connected(const geometry::ShapeMap& design, const std::vector<bool>& p) {
  const std::size_t n = design.size();
  std::vector<std::size_t> todo;
  std::vector<bool> seen(n, false);
  for (std::size_t i = 0; i < n && todo.empty(); ++i)
    if (p[i]) todo.push_back(i), seen[i] = true;
  std::size_t reached = 0;
  while (!todo.empty()) {
    const std::size_t i = todo.back();
    todo.pop_back();
    ++reached;
    for (geometry::Direction d : geometry::kDirections) {
      const int j = design.indexOf(geometry::neighbour(design.cells()[i], d));
      if (j >= 0 && p[static_cast<std::size_t>(j)] && !seen[static_cast<std::size_t>(j)])
        seen[static_cast<std::size_t>(j)] = true, todo.push_back(static_cast<std::size_t>(j));
    }
  }
  return reached == static_cast<std::size_t>(std::count(p.begin(), p.end(), true));
}

}  // namespace

TEST_CASE("the circuit's sites, successors and bad output equal the rule sets' on random states") {
  std::mt19937_64 rng(20261216);
  std::size_t checked = 0, trappedStates = 0, satChecks = 0;
  const std::size_t samples = samplesPerRun();
  for (const std::string& file : test::shapeFiles("shapes")) {
    geometry::ShapeMap design = geometry::readShapeFile(file);
    if (design.size() > 150 || design.size() < 2) continue;
    const DesignMasks masks(design);
    const std::size_t n = design.size(), words = masks.words();
    const std::size_t marker = masks.markerIndex();
    for (const std::string& rules : circuitRuleSets()) {
      INFO(file << " under " << rules);
      const Circuit circuit = buildCircuit(design, rules);
      const auto ruleSet = ruleSetNamed(rules).make(design, "");
      const bool protocol = ruleSet->protocolBytes() > 0;
      // A solver for the trapped output on a sample of states (the rule set does not matter).
      const bool satSample = rules == "row";
      CaDiCaL::Solver solver;
      Cnf cnf(solver);
      std::vector<int> latchVars, map;
      if (satSample) {
        latchVars = cnf.freshLatches(circuit.aig);
        map = cnf.frame(circuit.aig, latchVars);
      }
      for (std::size_t s = 0; s < samples; ++s) {
        State st;
        st.p.assign(n, false);
        st.p[marker] = true;
        st.protocol.assign(ruleSet->protocolBytes(), 0);
        ruleSet->initialProtocol(st.protocol);
        std::vector<Word> out(words);
        if (!protocol && s % 2 == 0) {
          // A random set containing the marker (not necessarily reachable or connected).
          const double density = std::uniform_real_distribution<double>(0.05, 0.95)(rng);
          for (std::size_t i = 0; i < n; ++i)
            if (i != marker) st.p[i] = std::bernoulli_distribution(density)(rng);
        } else {
          // A random walk under the rule set itself.
          const std::size_t steps = std::uniform_int_distribution<std::size_t>(0, n)(rng);
          for (std::size_t k = 0; k < steps; ++k) {
            const auto w = wordsOf(st.p, words);
            ruleSet->attachable({w}, st.protocol, {out});
            std::vector<std::size_t> sites;
            for (std::size_t i = 0; i < n; ++i)
              if ((out[i >> 6] >> (i & 63)) & 1u) sites.push_back(i);
            if (sites.empty()) break;
            const std::size_t site = sites[rng() % sites.size()];
            std::vector<std::uint8_t> next(st.protocol.size());
            ruleSet->attach({w}, st.protocol, site, next);
            st.protocol.swap(next);
            st.p[site] = true;
          }
        }
        const auto w = wordsOf(st.p, words);
        ruleSet->attachable({w}, st.protocol, {out});
        const std::vector<bool> latches = circuit.latchValues(st.p, st.protocol);
        // Witness for trapped: the unreachable cells and the holes they border.
        CellBits<kMaxWords> bits;
        for (std::size_t i = 0; i < words; ++i) bits.w[i] = w[i];
        const CellBits<kMaxWords> unreachable = masks.unreachable(bits);
        std::vector<bool> inputs(circuit.aig.inputCount(), false);
        for (std::size_t i = 0; i < n; ++i)
          if (unreachable.test(i) && circuit.region[i] != kFalse)
            inputs[varOf(circuit.region[i]) - 1] = true;
        // Hole inputs: those of the holes the region borders (exteriorOf lists them in the
        // order the circuit declares their inputs, after the site and region inputs).
        {
          std::size_t base = circuit.siteInputs.size();
          for (Lit r : circuit.region) base += r != kFalse;
          const Exterior ex = exteriorOf(design);
          for (std::size_t h = 0; h < ex.holes.size(); ++h)
            for (std::size_t d : ex.holes[h])
              if (unreachable.test(d)) inputs[base + h] = true;
        }
        const auto values = circuit.aig.evaluate(inputs, latches);
        bool anyAttachable = false;
        for (std::size_t i = 0; i < n; ++i) {
          const bool expected = (out[i >> 6] >> (i & 63)) & 1u;
          anyAttachable = anyAttachable || expected;
          // An over-approximating circuit (alg1) admits every site of the rule set, maybe more.
          if (circuit.overApproximate)
            REQUIRE((!expected || Aig::valueOf(values, circuit.attachable[i])));
          else
            REQUIRE(Aig::valueOf(values, circuit.attachable[i]) == expected);
        }
        const auto violations = violationsOf(design, masks, {w}, anyAttachable);
        bool deadEnd = false, blocked = false, trapped = false;
        for (const Violation& v : violations) {
          deadEnd = deadEnd || v.kind == Property::DeadEnd;
          blocked = blocked || v.kind == Property::Blocked;
          trapped = trapped || v.kind == Property::Trapped;
        }
        if (!circuit.overApproximate) {
          REQUIRE(Aig::valueOf(values, circuit.deadEnd) == deadEnd);
        } else {
          // Its dead end implies the rule set's; on a connected P with no trapped site they are
          // equal (alg1 has a site whenever a design site borders P: docs/rules-alg1-alg2.md).
          REQUIRE((!Aig::valueOf(values, circuit.deadEnd) || deadEnd));
          if (!trapped && connected(design, st.p))
            REQUIRE(Aig::valueOf(values, circuit.deadEnd) == deadEnd);
        }
        REQUIRE(Aig::valueOf(values, circuit.blocked) == blocked);
        trappedStates += trapped;
        REQUIRE(Aig::valueOf(values, circuit.trapped) == trapped);
        if (satSample && (s % 3 == 0 || !trapped)) {
          // No region at all when nothing is trapped; some region when something is.
          for (std::size_t l = 0; l < latches.size(); ++l)
            solver.assume(latches[l] ? latchVars[l] : -latchVars[l]);
          solver.assume(Cnf::lit(map, circuit.trapped));
          REQUIRE((solver.solve() == 10) == trapped);
          ++satChecks;
        }
        // The successor for one attachable site: cells and (protocol) faces.
        std::vector<std::size_t> sites;
        for (std::size_t i = 0; i < n; ++i)
          if ((out[i >> 6] >> (i & 63)) & 1u) sites.push_back(i);
        if (!sites.empty()) {
          const std::size_t site = sites[rng() % sites.size()];
          std::vector<std::uint8_t> next(st.protocol.size());
          ruleSet->attach({w}, st.protocol, site, next);
          std::vector<bool> np = st.p;
          np[site] = true;
          const auto choose = circuit.inputsChoosing(site);
          const auto v2 = circuit.aig.evaluate(choose, latches);
          const std::vector<bool> expected = circuit.latchValues(np, next);
          for (std::size_t l = 0; l < expected.size(); ++l)
            REQUIRE(Aig::valueOf(v2, circuit.aig.latch(l).next) == expected[l]);
        }
        // A refused or occupied site leaves the state as it is.
        const std::size_t other = rng() % n;
        if (!((out[other >> 6] >> (other & 63)) & 1u) &&
            !Aig::valueOf(values, circuit.attachable[other])) {
          const auto v3 = circuit.aig.evaluate(circuit.inputsChoosing(other), latches);
          for (std::size_t l = 0; l < latches.size(); ++l)
            REQUIRE(Aig::valueOf(v3, circuit.aig.latch(l).next) == latches[l]);
        }
        ++checked;
      }
    }
  }
  CHECK(checked >= 10000);
  CHECK(trappedStates > 100);
  CHECK(satChecks > 500);
}
