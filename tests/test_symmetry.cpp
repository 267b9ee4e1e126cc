// Symmetry reduction for one design (`cairn verify --symmetry`, verifier/DesignSymmetry.h): the
// groups found, reduced runs against full runs on every symmetric design of the shape library
// (verdict, every count, counterexample length, and the counterexample replayed under the plain
// rule set), and the command line: JSON and text, the replay line, refusals and --max-states.

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "geometry/ShapeParser.h"
#include "geometry/SquareSymmetry.h"
#include "tests/CliRunner.h"
#include "tests/ShapeLibrary.h"
#include "verifier/DesignMasks.h"
#include "verifier/DesignSymmetry.h"
#include "verifier/Explorer.h"
#include "verifier/Replay.h"
#include "verifier/RuleSet.h"

using cairn::geometry::ShapeMap;
using cairn::geometry::Symmetry;
using cairn::test::runCairn;
using cairn::test::sourcePath;
using namespace cairn::verifier;

namespace {

// The rule sets --symmetry applies to, with the variant they are built with (alg1 1C is 1B in the
// verifier; 1A is refused).
const std::vector<std::pair<std::string, std::string>> kReducible = {
    {"adjacent", ""}, {"physical", ""}, {"row", ""}, {"alg2", ""}, {"alg2-fixed", ""},
    {"alg1", "1B"}};

ShapeMap square(int side) {
  char name[64];
  std::snprintf(name, sizeof name, "shapes/squares-centre/square-%02d.shape", side);
  return cairn::geometry::readShapeFile(sourcePath(name));
}

std::vector<std::string> names(const std::vector<Symmetry>& gs) {
  std::vector<std::string> out;
  for (Symmetry g : gs) out.emplace_back(toString(g));
  return out;
}

TEST_CASE("design symmetry: the group fixing design and marker, within the rule set's") {
  const ShapeMap sq = square(5);
  auto rules = ruleSetNamed("row").make(sq, "");
  DesignSymmetry s = symmetryFor(sq, ruleSetNamed("row"), "", *rules);
  CHECK(s.order() == 8);
  CHECK(names(s.generators) == std::vector<std::string>{"rotate 90", "reflect x -> -x"});
  // Every element permutes the cells and fixes the marker; compose and inverse agree with Symmetry.
  const std::size_t marker = static_cast<std::size_t>(sq.indexOf({0, 0}));
  for (std::size_t a = 0; a < s.order(); ++a) {
    CHECK(s.cellImage[a][marker] == marker);
    std::vector<bool> hit(sq.size());
    for (auto j : s.cellImage[a]) hit[j] = true;
    CHECK(std::find(hit.begin(), hit.end(), false) == hit.end());
    CHECK(s.compose[a][s.inverse[a]] == 0);
    for (std::size_t b = 0; b < s.order(); ++b)
      CHECK(s.group[s.compose[a][b]] == s.group[a] * s.group[b]);
  }

  // alg1 respects rotations only.
  auto alg1 = ruleSetNamed("alg1").make(sq, "1B");
  s = symmetryFor(sq, ruleSetNamed("alg1"), "1B", *alg1);
  CHECK(s.order() == 4);
  CHECK(names(s.generators) == std::vector<std::string>{"rotate 90"});
  for (Symmetry g : s.group) CHECK(g.isRotation());

  // Moving the marker off the centre leaves the reflection across the middle row.
  const ShapeMap off = sq.withMarkerAt({1, 0});
  rules = ruleSetNamed("row").make(off, "");
  s = symmetryFor(off, ruleSetNamed("row"), "", *rules);
  CHECK(names(s.group) == std::vector<std::string>{"identity", "reflect, rotate 180"});

  // 1A: refused, saying why.
  ShapeMap withEdge = cairn::geometry::readShapeFile(
      sourcePath("shapes/adversarial/marker-edge-outward-1a.shape"));
  auto a1 = ruleSetNamed("alg1").make(withEdge, "1A");
  CHECK_THROWS_WITH(symmetryFor(withEdge, ruleSetNamed("alg1"), "1A", *a1),
                    Catch::Contains("alg1 1A") && Catch::Contains("marker's distinct edge"));
}

// Reduced runs whose canonical state count passes this are not compared: the full run would be up
// to eight times larger, and the test is to stay quick. The 6x6 and larger centre squares and the
// larger library designs are skipped (over a third of the symmetric pairs; the count is printed);
// bench/bench_symmetry.cpp compares the squares up to 8x8.
constexpr std::uint64_t kReducedLimit = 10000;

TEST_CASE("reduced and full runs agree on every symmetric design in shapes/") {
  std::size_t compared = 0, skipped = 0, failing = 0, reduced = 0;
  for (const std::string& file : cairn::test::shapeFiles("shapes")) {
    ShapeMap design;
    try {
      design = cairn::geometry::readShapeFile(file);
    } catch (const std::exception&) {
      continue;  // inputs that are meant not to parse
    }
    if (design.empty() || design.size() > kMaxVerifierCells) continue;
    for (const auto& [name, variant] : kReducible) {
      const RuleSetInfo& info = ruleSetNamed(name);
      std::unique_ptr<RuleSet> rules;
      try {
        rules = info.make(design, variant);
      } catch (const std::invalid_argument&) {
        continue;
      }
      const DesignSymmetry sym = symmetryFor(design, info, variant, *rules);
      if (sym.order() == 1) continue;
      INFO(file << " under " << name << ", group of order " << sym.order());
      SearchOptions options;
      options.threads = 2;
      options.maxStates = kReducedLimit;
      const Verification r = exploreSymmetric(design, *rules, name, options, sym);
      if (r.verdict == Verdict::Incomplete) {
        ++skipped;
        continue;
      }
      options.maxStates = 0;
      const Verification f = explore(design, *rules, name, options);
      ++compared;
      REQUIRE(r.symmetry);
      CHECK(r.verdict == f.verdict);
      CHECK(r.stats.states == f.stats.states);
      CHECK(r.stats.protocolStates == f.stats.protocolStates);
      CHECK(r.stats.transitions == f.stats.transitions);
      CHECK(r.stats.violations == f.stats.violations);
      CHECK(r.stats.layerStates == f.stats.layerStates);
      CHECK(r.stats.layers == f.stats.layers);
      CHECK(r.symmetry->states <= f.stats.states);
      CHECK(r.symmetry->protocolStates <= f.stats.protocolStates);
      if (r.symmetry->states < f.stats.states) ++reduced;
      // The explored counts are the orbits: at least full / order of them.
      CHECK(r.symmetry->states * sym.order() >= f.stats.states);
      REQUIRE(r.counterexample.has_value() == f.counterexample.has_value());
      if (!r.counterexample) continue;
      ++failing;
      CHECK(r.counterexample->trace.size() == f.counterexample->trace.size());
      CHECK(r.stats.counterexampleLayer == f.stats.counterexampleLayer);
      // The expanded trace is a real one: the plain rule set permits every step on this design,
      // and the final structure has the violation named.
      const ReplayResult replayed = replay(design, *rules, r.counterexample->trace);
      CHECK_FALSE(replayed.refused.has_value());
      CHECK(replayed.structure == r.counterexample->structure);
      bool named = false;
      for (const Violation& v : replayed.violations) named = named || v.kind == r.counterexample->kind;
      CHECK(named);
      REQUIRE(!replayed.violations.empty());
    }
  }
  WARN("compared " << compared << " symmetric (design, rule set) pairs, " << reduced
                   << " of them with fewer states explored, " << failing
                   << " with a counterexample; skipped " << skipped
                   << " whose reduced run passes " << kReducedLimit << " states");
  CHECK(compared >= 40);
  CHECK(reduced >= 20);
  CHECK(failing >= 5);
}

TEST_CASE("the reduced run does not depend on the number of threads") {
  const ShapeMap sq = square(5);
  for (const char* name : {"row", "alg2"}) {
    const RuleSetInfo& info = ruleSetNamed(name);
    auto rules = info.make(sq, "");
    const DesignSymmetry sym = symmetryFor(sq, info, "", *rules);
    SearchOptions one, two;
    one.threads = 1;
    two.threads = 2;
    two.successorBudgetBytes = 4096;  // merge often, as large runs do
    const Verification a = exploreSymmetric(sq, *rules, name, one, sym);
    const Verification b = exploreSymmetric(sq, *rules, name, two, sym);
    CHECK(a.verdict == b.verdict);
    CHECK(a.stats.states == b.stats.states);
    CHECK(a.symmetry->states == b.symmetry->states);
    CHECK(a.symmetry->transitions == b.symmetry->transitions);
    CHECK(a.counterexample.has_value() == b.counterexample.has_value());
    if (a.counterexample) CHECK(a.counterexample->trace == b.counterexample->trace);
  }
}

TEST_CASE("cairn verify --symmetry: the document, the text, the replay line, refusals, limits") {
  const std::string sq5 = "'" + sourcePath("shapes/squares-centre/square-05.shape") + "'";
  const auto plain = runCairn("verify " + sq5 + " --rules row --json");
  auto r = runCairn("verify " + sq5 + " --rules row --symmetry --json");
  REQUIRE(plain.exitCode == 0);
  REQUIRE(r.exitCode == 0);
  const auto p = nlohmann::json::parse(plain.out), d = nlohmann::json::parse(r.out);
  CHECK(d["verdict"] == "correct");
  CHECK(d["states"] == p["states"]);
  CHECK(d["transitions"] == p["transitions"]);
  CHECK(d["layer_states"] == p["layer_states"]);
  CHECK(p["symmetry"].is_null());
  CHECK(d["symmetry"]["order"] == 8);
  CHECK(d["symmetry"]["generators"] == nlohmann::json({"rotate 90", "reflect x -> -x"}));
  CHECK(d["symmetry"]["elements"].size() == 8);
  const auto explored = d["symmetry"]["states_explored"].get<std::uint64_t>();
  CHECK(explored * 8 >= p["states"].get<std::uint64_t>());
  CHECK(explored * 6 < p["states"].get<std::uint64_t>());

  // --max-states counts the canonical states: a limit the full run passes is enough here.
  const std::string limit = " --max-states " + std::to_string(explored);
  CHECK(runCairn("verify " + sq5 + " --rules row --json" + limit).exitCode == 3);
  r = runCairn("verify " + sq5 + " --rules row --symmetry --json" + limit);
  CHECK(r.exitCode == 0);
  r = runCairn("verify " + sq5 + " --rules row --symmetry --json --max-states " +
               std::to_string(explored - 1));
  CHECK(r.exitCode == 3);
  CHECK(nlohmann::json::parse(r.out)["limit"] == "states");

  // Text: the group and both counts; a counterexample's replay line replays under the plain
  // rule set (physical fails on the 5x5 square).
  r = runCairn("verify " + sq5 + " --rules physical --symmetry");
  REQUIRE(r.exitCode == 1);
  CHECK(r.out.find("symmetry: group of order 8 (generated by rotate 90, reflect x -> -x)") !=
        std::string::npos);
  CHECK(r.out.find("canonical states") != std::string::npos);
  const std::string prefix = "replay it: " + std::string(CAIRN_BINARY) + " ";
  const std::size_t at = r.out.find(prefix);
  REQUIRE(at != std::string::npos);
  const std::string line =
      r.out.substr(at + prefix.size(), r.out.find('\n', at) - at - prefix.size());
  const auto rr = runCairn(line);
  INFO(line << "\n" << rr.out << rr.err);
  CHECK(rr.exitCode == 1);
  CHECK(rr.out.find("violates") != std::string::npos);
  CHECK(rr.out.find("refused") == std::string::npos);

  // Refusals, each saying why (exit 2).
  const std::string edge =
      "'" + sourcePath("shapes/adversarial/marker-edge-outward-1a.shape") + "'";
  r = runCairn("verify " + edge + " --rules alg1 --variant 1A --symmetry");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("alg1 1A") != std::string::npos);
  r = runCairn("verify " + sq5 + " --rules row --symmetry --engine pdr");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("--symmetry") != std::string::npos);
  // With --robots it is robot symmetry, which 1B sharing sites does not allow: said, not refused.
  r = runCairn("verify " + sq5 + " --robots 2 --algorithm 1B --symmetry --max-states 100 --json");
  CHECK(r.exitCode == 3);
  const auto robots = nlohmann::json::parse(r.out)["robot_symmetry"];
  CHECK(robots["applied"] == false);
  CHECK(robots["reason"].get<std::string>().find("1B") != std::string::npos);

  // A design without symmetry about its marker: unreduced, with a note.
  r = runCairn("verify " + sq5 + " --rules row --marker 1,2 --symmetry --json");
  CHECK(r.exitCode == 0);
  CHECK(nlohmann::json::parse(r.out)["symmetry"]["order"] == 1);
  CHECK(r.err.find("no symmetry about the marker") != std::string::npos);

  // --all-markers: each marker with its own group; the totals are the unreduced ones.
  const auto allPlain = runCairn("verify " + sq5 + " --rules row --all-markers --json");
  r = runCairn("verify " + sq5 + " --rules row --all-markers --symmetry --json");
  REQUIRE(r.exitCode == allPlain.exitCode);
  const auto ap = nlohmann::json::parse(allPlain.out), ar = nlohmann::json::parse(r.out);
  CHECK(ar["states"] == ap["states"]);
  CHECK(ar["markers"][12]["symmetry"]["order"] == 8);
}

}  // namespace
