// The Fig. 7 reproduction: the line plot, the swarm snapshot,
// the report built from given run results, and `cairn fig7` end to end on small sizes.

#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "CliRunner.h"
#include "reports/Fig7Report.h"
#include "reports/LinePlot.h"
#include "reports/SwarmSvg.h"

using namespace cairn;
using geometry::Algorithm;
using geometry::Cell;
using geometry::Direction;

namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

}  // namespace

TEST_CASE("line plot: one polyline per series, one error bar per point, labels and legend") {
  reports::LinePlot p;
  p.title = "steps";
  p.xLabel = "side length";
  p.yLabel = "perimeter steps";
  p.x = {4, 6, 8, 10};
  p.series = {{"1A", {10, 20, 30, 40}, {9, 18, 27, 36}, {11, 22, 33, 44}},
              {"2", {1, 2, 3, 4}, {1, 1, 2, 3}, {2, 3, 4, 5}},
              {"no bars", {5, 5, 5, 5}, {}, {}}};
  const std::string svg = reports::renderLinePlot(p);
  CHECK(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0) == 0);
  CHECK(count(svg, "class=\"series\"") == 3);
  CHECK(count(svg, "class=\"point\"") == 12);
  CHECK(count(svg, "class=\"error-bar\"") == 8);
  CHECK(count(svg, "class=\"legend-entry\"") == 3);
  CHECK(count(svg, "class=\"x-tick\"") == 4);
  CHECK(svg.find("class=\"x-label\" x=") != std::string::npos);
  CHECK(svg.find(">side length</text>") != std::string::npos);
  CHECK(svg.find(">perimeter steps</text>") != std::string::npos);
  CHECK(svg.find("data-name=\"no bars\"") != std::string::npos);
  // Linear y from 0: ticks 0, 10, ..., 50 (nice steps of 10 for a maximum of 44).
  CHECK(count(svg, "class=\"y-tick\"") == 6);
  CHECK(svg.find(">50</text>") != std::string::npos);
}

TEST_CASE("line plot: a log y axis has a tick per decade") {
  reports::LinePlot p;
  p.x = {1, 2};
  p.series = {{"s", {50, 5000}, {}, {}}};
  p.logY = true;
  const std::string svg = reports::renderLinePlot(p);
  // 50..5000 spans the decades 10..10000.
  CHECK(count(svg, "class=\"y-tick\"") == 4);
  CHECK(svg.find(">10000</text>") != std::string::npos);
  CHECK(svg.find(">10</text>") != std::string::npos);
}

TEST_CASE("line plot: a series of the wrong length is refused with its name") {
  reports::LinePlot p;
  p.x = {1, 2, 3};
  p.series = {{"short", {1, 2}, {}, {}}};
  CHECK_THROWS_WITH(reports::renderLinePlot(p),
                    "line plot: series 'short' has 2 values for 3 x values");
}

namespace {

// The 3 x 3 square around the marker, three blocks of it attached and one misplaced east of it.
struct SwarmFixture {
  geometry::ShapeMap design;
  planner::SwarmView view;
  SwarmFixture() {
    std::vector<Cell> cells;
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x) cells.push_back({x, y});
    design = geometry::ShapeMap(cells);
    view.design = &design;
    view.blocks = {{0, 0}, {1, 0}, {0, 1}, {3, 0}};
    // Robots 1 and 2 share a site; robot 3 is lost and carries nothing.
    view.robots = {{1, {-1, 0}, Direction::South, true, false},
                   {2, {-1, 0}, Direction::South, true, false},
                   {3, {1, 1}, Direction::West, false, true}};
    view.caption = "2, tick 7, 3 of 9 blocks";
  }
};

std::set<std::pair<std::string, std::string>> robotCentres(const std::string& svg) {
  std::set<std::pair<std::string, std::string>> centres;
  const std::regex circle(
      "<g class=\"robot[^>]*><title>[^<]*</title><circle cx=\"([^\"]+)\" cy=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), circle); it != std::sregex_iterator();
       ++it)
    centres.insert({(*it)[1], (*it)[2]});
  return centres;
}

}  // namespace

TEST_CASE("swarm snapshot: blocks, sites, robots each visible, the caption") {
  SwarmFixture f;
  const std::string svg = reports::swarmSvg(f.view);
  CHECK(count(svg, "<rect class=\"block") == 4);
  CHECK(count(svg, "<rect class=\"block misplaced\"") == 1);
  CHECK(count(svg, "<g class=\"robot") == 3);
  CHECK(count(svg, "<g class=\"robot lost\"") == 1);
  CHECK(count(svg, "<g class=\"robot carrying\"") == 2);
  // The two robots on (-1, 0) are drawn at different places.
  CHECK(robotCentres(svg).size() == 3);
  // The box: x -2..4 (grown to the misplaced block, plus the margin), y -2..2: 35 sites, 4 of
  // them blocks; 6 design sites still grey, 25 black.
  CHECK(count(svg, "fill=\"#b8b8b8\" stroke=\"#666\"") == 6);
  CHECK(count(svg, "fill=\"#111111\" stroke=\"#666\"") == 25);
  CHECK(count(svg, "class=\"marker\"") == 1);
  CHECK(count(svg, "class=\"face-bar") == 0);
  CHECK(svg.find(">2, tick 7, 3 of 9 blocks</text>") != std::string::npos);
  CHECK(svg.find(">lost robot</text>") != std::string::npos);
  CHECK(svg.find("href") == std::string::npos);  // self-contained
}

TEST_CASE("swarm snapshot: Alg 2 face states as four bars per block in their colours") {
  SwarmFixture f;
  f.view.faces = {{3, 1, 0, 2}, {0, 0, 3, 1}, {1, 1, 1, 1}, {0, 0, 0, 0}};
  const std::string svg = reports::swarmSvg(f.view);
  CHECK(count(svg, "class=\"face-bar") == 16);
  CHECK(count(svg, "class=\"face-bar closed\"") == 7);
  CHECK(count(svg, "class=\"face-bar open\"") == 6);
  CHECK(count(svg, "class=\"face-bar corner\"") == 1);
  CHECK(count(svg, "class=\"face-bar done\"") == 2);
  CHECK(svg.find(">corner</text>") != std::string::npos);  // the legend names the states
}

TEST_CASE("fig7 squares: corner marker with its edge out for 1A, centre for the others") {
  const auto corner = reports::fig7Square(4, reports::Fig7Marker::Corner);
  CHECK(corner.size() == 16);
  CHECK(corner.markerEdge() == Direction::North);
  CHECK(corner.bounds().minX == 0);
  CHECK(corner.bounds().maxX == 3);
  CHECK(corner.bounds().minY == -3);
  CHECK(corner.bounds().maxY == 0);
  const auto centre = reports::fig7Square(4, reports::Fig7Marker::Centre);
  CHECK(centre.size() == 16);
  CHECK(!centre.markerEdge());
  CHECK(centre.bounds().minX == -2);
  CHECK(centre.bounds().maxX == 1);
  CHECK(centre.bounds().minY == -1);
  CHECK(centre.bounds().maxY == 2);
  reports::Fig7Settings s;
  CHECK(s.markerFor(Algorithm::A1A) == reports::Fig7Marker::Corner);
  CHECK(s.markerFor(Algorithm::A2) == reports::Fig7Marker::Centre);
  s.marker = reports::Fig7Marker::Corner;
  CHECK(s.markerFor(Algorithm::A1B) == reports::Fig7Marker::Corner);
}

namespace {

// Given results shaped like the paper's Fig. 7 (steps 1A > 1B > 1C > 2, ten times 1A / 2;
// sites 1A 2, 1B and 1C about 6, 2 growing; ticks 1A > 1B > 1C > 2) at sizes 4 and 6, two runs
// each.
reports::Fig7Data paperLike() {
  reports::Fig7Data d;
  d.settings.sizes = {4, 6};
  d.settings.algorithms = {Algorithm::A1A, Algorithm::A1B, Algorithm::A1C, Algorithm::A2};
  d.settings.runs = 2;
  d.settings.robots = 10;
  d.settings.seed = 5;
  d.semantics = "share-sites, no-drop-on-robot";
  const double steps[4] = {1000, 400, 300, 100}, sites[4] = {2, 6, 6.5, 10};
  const std::uint64_t ticks[4] = {400, 200, 100, 50};
  for (int n : d.settings.sizes)
    for (int k = 0; k < 4; ++k) {
      reports::Fig7Series s{n, d.settings.algorithms[k], {}};
      for (int r = 0; r < 2; ++r) {
        planner::RunResult res;
        res.seed = 5 + r;
        // Runs differ by +-10% around the mean, sites of 2 grow with n.
        res.steps = static_cast<std::uint64_t>(steps[k] * n * (r ? 1.1 : 0.9));
        res.maxSites = static_cast<std::uint64_t>(sites[k] * (k == 3 ? n / 2 : 1) + r);
        res.ticks = ticks[k];
        res.blocksAttached = static_cast<std::uint64_t>(n * n - 1);
        res.complete = true;
        res.endReason = "complete";
        s.runs.push_back(res);
      }
      d.series.push_back(s);
    }
  return d;
}

}  // namespace

TEST_CASE("fig7 report: SPEC's JSON fields, means per size, findings checked") {
  const auto d = paperLike();
  const auto j = reports::fig7Json(d);
  CHECK(j["sizes"] == nlohmann::json::array({4, 6}));
  REQUIRE(j["algorithms"].size() == 4);
  for (const char* a : {"1A", "1B", "1C", "2"}) {
    REQUIRE(j["algorithms"].contains(a));
    CHECK(j["algorithms"][a]["steps"].size() == 2);
    CHECK(j["algorithms"][a]["max_sites"].size() == 2);
    CHECK(j["algorithms"][a]["complete"] == nlohmann::json::array({2, 2}));
  }
  // 1A at side 6: runs 5400 and 6600.
  CHECK(j["algorithms"]["1A"]["steps"][1].get<double>() == Approx(6000));
  CHECK(j["algorithms"]["1A"]["steps_min"][1].get<double>() == Approx(5400));
  CHECK(j["algorithms"]["1A"]["steps_max"][1].get<double>() == Approx(6600));
  // 2 at side 6: sites 30 and 31.
  CHECK(j["algorithms"]["2"]["max_sites"][1].get<double>() == Approx(30.5));
  CHECK(j["algorithms"]["1A"]["marker"] == "corner");
  CHECK(j["algorithms"]["2"]["marker"] == "centre");
  REQUIRE(j["findings"].size() == 5);
  for (const auto& f : j["findings"]) CHECK(f["holds"] == true);
  CHECK(j["algorithms"]["1C"]["ticks"] == nlohmann::json::array({100.0, 100.0}));
  CHECK(j["findings"][0]["detail"].get<std::string>().rfind("ratio 10.0 at side 6", 0) == 0);

  const std::string text = reports::fig7Text(d);
  CHECK(count(text, "PASS") == 5);
  CHECK(text.find("mean ticks to completion (sd)") != std::string::npos);
  CHECK(text.find("incomplete runs: 0") != std::string::npos);
}

TEST_CASE("fig7 report: a finding the data contradict is a FAIL naming the figures") {
  auto d = paperLike();
  // 1B as many sites as 2 and more steps than 1A: (b), (c) and (d) fail, (a) and (e) hold.
  for (auto& s : d.series)
    if (s.algorithm == Algorithm::A1B)
      for (auto& r : s.runs) {
        r.maxSites = 40;
        r.steps = 10 * r.steps;
      }
  const auto f = reports::checkFindings(d);
  REQUIRE(f.size() == 5);
  CHECK(f[0].holds == true);
  CHECK(f[1].holds == false);
  CHECK(f[2].holds == false);
  CHECK(f[3].holds == false);
  CHECK(f[4].holds == true);
  CHECK(f[1].detail.find("holds at 0 of 2 sizes (not at 4, 6)") != std::string::npos);
  // 2 slower than 1C: (e) fails.
  for (auto& s : d.series)
    if (s.algorithm == Algorithm::A2)
      for (auto& r : s.runs) r.ticks = 150;
  const auto e = reports::checkFindings(d)[4];
  CHECK(e.holds == false);
  CHECK(e.detail == "1A 400, 1B 200, 1C 100, 2 150 at side 6; holds at 0 of 2 sizes (not at 4, 6)");
  // Without 1B and 1C, only (a) can be checked.
  d.settings.algorithms = {Algorithm::A1A, Algorithm::A2};
  const auto g = reports::checkFindings(d);
  CHECK(g[0].holds == true);
  CHECK(!g[1].holds.has_value());
  CHECK(!g[2].holds.has_value());
  CHECK(!g[3].holds.has_value());
  CHECK(!g[4].holds.has_value());
  CHECK(count(reports::fig7Text(d), "SKIP") == 4);
}

TEST_CASE("fig7 report: CSV has one row per run; an incomplete run is named by its seed") {
  auto d = paperLike();
  d.series[5].runs[1].complete = false;  // side 6, 1B, seed 6
  d.series[5].runs[1].endReason = "tick limit";
  const std::string csv = reports::fig7Csv(d);
  std::istringstream in(csv);
  std::string header, line;
  std::getline(in, header);
  CHECK(header ==
        "size,algorithm,marker,run,seed,steps,max_sites,ticks,blocks_attached,messages,"
        "lost_robots,complete,end_reason");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  CHECK(rows == 2 * 4 * 2);
  CHECK(csv.find("\n6,1B,centre,1,6,2640,7,200,35,0,0,false,\"tick limit\"\n") !=
        std::string::npos);
  const auto bad = reports::incompleteRuns(d);
  REQUIRE(bad.size() == 1);
  CHECK(bad[0] == "size 6, 1B, seed 6 (tick limit)");
}

TEST_CASE("fig7 report: both plots carry one line per algorithm and min-max bars") {
  const auto d = paperLike();
  for (const std::string& svg : {reports::fig7StepsSvg(d), reports::fig7SitesSvg(d)}) {
    CHECK(count(svg, "class=\"series\"") == 4);
    CHECK(count(svg, "class=\"error-bar\"") == 8);
    CHECK(svg.find("error bars: min to max over the runs") != std::string::npos);
    CHECK(svg.find(">side length of the square (blocks)</text>") != std::string::npos);
  }
  CHECK(reports::fig7StepsSvg(d).find("log scale") != std::string::npos);
}

TEST_CASE("line plot: a value without data leaves a gap, not a point") {
  reports::LinePlot p;
  p.x = {1, 2, 3};
  const double nan = std::nan("");
  p.series = {{"gap", {1, nan, 3}, {1, nan, 2}, {1, nan, 4}}};
  const std::string svg = reports::renderLinePlot(p);
  CHECK(count(svg, "class=\"point\"") == 2);
  CHECK(count(svg, "class=\"error-bar\"") == 2);
  CHECK(svg.find("nan") == std::string::npos);
  // Two moves, no line through the missing point.
  const auto d = svg.find("data-name=\"gap\" d=\"");
  REQUIRE(d != std::string::npos);
  const std::string path = svg.substr(d, svg.find('"', d + 19) - d);
  CHECK(count(path, "M") == 2);
  CHECK(count(path, "L") == 0);
}

TEST_CASE("fig7 report: means are over the complete runs only") {
  auto d = paperLike();
  d.series[5].runs[1].complete = false;  // side 6, 1B: 2160 (complete) and 2640 (not)
  const auto j = reports::fig7Json(d);
  CHECK(j["algorithms"]["1B"]["complete"] == nlohmann::json::array({2, 1}));
  CHECK(j["algorithms"]["1B"]["steps"][1].get<double>() == Approx(2160));
  for (auto& r : d.series[5].runs) r.complete = false;
  const auto k = reports::fig7Json(d);
  // NaN in the model, null in the document a reader parses.
  CHECK(k["algorithms"]["1B"]["steps"][1].dump() == "null");
  CHECK(reports::fig7Text(d).find("incomplete runs: 2") != std::string::npos);
}

// ---- `cairn fig7` end to end (small sizes, so the suite stays fast) ----

using cairn::test::runCairn;
using cairn::test::slurp;

TEST_CASE("cairn fig7 --json: SPEC's fields, one mean per size, every run complete") {
  const auto r = runCairn("fig7 --sizes 4,6 --runs 2 --seed 3 --json");
  INFO(r.err);
  CHECK(r.exitCode == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["sizes"] == nlohmann::json::array({4, 6}));
  REQUIRE(j["algorithms"].size() == 4);
  for (const char* a : {"1A", "1B", "1C", "2"}) {
    INFO(a);
    REQUIRE(j["algorithms"].contains(a));
    REQUIRE(j["algorithms"][a]["steps"].size() == 2);
    REQUIRE(j["algorithms"][a]["max_sites"].size() == 2);
    CHECK(j["algorithms"][a]["steps"][0].is_number());
    CHECK(j["algorithms"][a]["max_sites"][1].is_number());
    CHECK(j["algorithms"][a]["complete"] == nlohmann::json::array({2, 2}));
  }
  CHECK(j["runs"] == 2);
  CHECK(j["robots"] == 10);
  CHECK(j["findings"].size() == 5);
  // Progress goes to stderr, one line per size and algorithm.
  CHECK(count(r.err, "cairn fig7: side ") == 8);
}

TEST_CASE("cairn fig7 --out: the CSV has one row per run, the plots one line per algorithm") {
  const std::string dir = "/tmp/cairn_test_fig7_" + std::to_string(::getpid());
  const auto r = runCairn("fig7 --sizes 4,6 --runs 2 --algorithms 2,1C --out " + dir);
  INFO(r.err);
  CHECK(r.exitCode == 0);
  const std::string csv = slurp(dir + "/fig7.csv");
  CHECK(csv.rfind("size,algorithm,marker,run,seed,steps,max_sites,ticks,", 0) == 0);
  CHECK(count(csv, "\n") == 1 + 2 * 2 * 2);
  CHECK(count(csv, "\n4,2,centre,") == 2);
  CHECK(count(csv, "\n6,1C,centre,1,2,") == 1);
  for (const char* f : {"/fig7-steps.svg", "/fig7-sites.svg"}) {
    const std::string svg = slurp(dir + f);
    CHECK(count(svg, "class=\"series\"") == 2);
    CHECK(count(svg, "class=\"error-bar\"") == 4);
  }
  // The table (stdout) names the markers and checks the findings it can.
  CHECK(r.out.find("markers: 2 centre 1C centre") != std::string::npos);
  CHECK(r.out.find("(a) SKIP") != std::string::npos);
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST_CASE("cairn fig7: a run short of the design exits 1 naming its seed") {
  const auto r = runCairn("fig7 --sizes 4 --runs 2 --seed 7 --algorithms 2 --max-ticks 3");
  CHECK(r.exitCode == 1);
  CHECK(r.err.find("the final structure is not the design: size 4, 2, seed 7") !=
        std::string::npos);
  CHECK(r.err.find("size 4, 2, seed 8") != std::string::npos);
  CHECK(r.out.find("incomplete runs: 2") != std::string::npos);
}

TEST_CASE("cairn fig7: bad options exit 2 with a message naming the option") {
  auto r = runCairn("fig7 --sizes 4,x");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("--sizes: expected comma-separated side lengths from 2 to 100, not 'x'") !=
        std::string::npos);
  r = runCairn("fig7 --sizes 1");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("not '1'") != std::string::npos);
  r = runCairn("fig7 --sizes 4,4");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("--sizes: side length 4 is given twice") != std::string::npos);
  r = runCairn("fig7 --algorithms 1A,3");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("--algorithms: expected 1A, 1B, 1C or 2, not '3'") != std::string::npos);
  r = runCairn("fig7 --marker middle");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("--marker: expected corner or centre, not 'middle'") != std::string::npos);
  r = runCairn("fig7 --runs 0");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("--runs: expected 1 to 1000, not 0") != std::string::npos);
}
