// What a new user meets first: misspelled subcommands, hints that must work when pasted back,
// legends that explain every glyph, exit codes that say what happened, and messages that show
// what is in the file. Each case is one rough edge seen in use.

#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "geometry/ShapeParser.h"
#include "planner/Simulator.h"
#include "reports/GridText.h"
#include "reports/HtmlReport.h"
#include "tests/CliRunner.h"

using cairn::test::runCairn;
using cairn::test::sourcePath;

namespace {

std::filesystem::path scratchDir(const std::string& tag) {
  static int n = 0;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("cairn_usability_" + std::to_string(::getpid()) + "_" + tag + "_" +
                    std::to_string(n++));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string writeFile(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

const std::string kDefault = sourcePath("shapes/default.shape");

// Whether this machine can open a pseudo-terminal at all: a chroot without /dev/pts mounted (a
// fresh debootstrap root with only /proc bound in) cannot, and the terminal tests then say so
// and check nothing, rather than fail on a machine that has no terminal to offer.
bool terminalsAvailable() {
  int master = -1, slave = -1;
  if (openpty(&master, &slave, nullptr, nullptr, nullptr) != 0) return false;
  close(master);
  close(slave);
  return true;
}

// Runs cairn with stdout and stderr on a pseudo-terminal, as in a person's shell; `env` is
// prepended to the command ("NO_COLOR=1"). The terminal turns "\n" into "\r\n".
cairn::test::CliResult runOnTerminal(const std::string& args, const std::string& env = "") {
  int master = -1;
  const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const std::string cmd = "unset NO_COLOR; TERM=xterm " + env + " exec '" + CAIRN_BINARY +
                            "' " + args + " </dev/null";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  cairn::test::CliResult r;
  char buf[4096];
  for (ssize_t n; (n = read(master, buf, sizeof buf)) > 0;) r.out.append(buf, n);
  int status = 0;
  waitpid(pid, &status, 0);
  close(master);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

bool hasEscape(const std::string& s) { return s.find('\x1b') != std::string::npos; }

}  // namespace

TEST_CASE("a misspelled subcommand is named, with the nearest one suggested") {
  const auto r = runCairn("valdate x.shape");
  CHECK(r.exitCode == 2);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Catch::Contains("unknown subcommand 'valdate'; did you mean validate?"));
  const auto far = runCairn("frobnicate");
  CHECK(far.exitCode == 2);
  CHECK_THAT(far.err, Catch::Contains("unknown subcommand 'frobnicate'; the subcommands are"));
  CHECK_THAT(far.err, Catch::Contains(" verify"));
  const auto json = runCairn("verfy --json");
  CHECK(json.exitCode == 2);
  const auto doc = nlohmann::json::parse(json.out);
  CHECK(doc["error"]["kind"] == "usage");
  CHECK_THAT(doc["error"]["message"].get<std::string>(), Catch::Contains("did you mean verify?"));
}

TEST_CASE("cairn help and -V work as people type them") {
  const auto help = runCairn("help");
  CHECK(help.exitCode == 0);
  CHECK_THAT(help.out, Catch::Contains("validate"));
  const auto helpVerify = runCairn("help verify");
  CHECK(helpVerify.exitCode == 0);
  CHECK_THAT(helpVerify.out, Catch::Contains("--rules"));
  const auto version = runCairn("-V");
  CHECK(version.exitCode == 0);
  CHECK_THAT(version.out, Catch::StartsWith("cairn "));
}

TEST_CASE("every subcommand's --help states its exit codes") {
  for (const char* sub : {"validate", "verify", "replay", "simulate", "plan", "report", "fig7",
                          "sweep", "rules", "export-promela", "export-aiger",
                          "check-certificate"}) {
    const auto r = runCairn(std::string(sub) + " --help");
    INFO(sub << ":\n" << r.out);
    CHECK(r.exitCode == 0);
    CHECK_THAT(r.out, Catch::Contains("Exit 0"));
  }
}

TEST_CASE("verify --marker: the header names the marker and the replay hint works as printed") {
  const auto r = runCairn("verify '" + kDefault + "' --rules physical --marker 1,1");
  REQUIRE(r.exitCode == 1);
  CHECK_THAT(r.out, Catch::Contains("marker at the file's (1,1)"));
  CHECK_THAT(r.out, !Catch::Contains("marker (0, 0))"));
  // The hint names the binary as it was run (by its path here), so it runs pasted back as is.
  const std::string prefix = "replay it: " + std::string(CAIRN_BINARY) + " ";
  const auto at = r.out.find(prefix);
  REQUIRE(at != std::string::npos);
  std::string hint = r.out.substr(at + prefix.size());
  hint = hint.substr(0, hint.find('\n'));
  CHECK_THAT(hint, Catch::Contains("--marker 1,1"));
  // The hint, pasted back: the same violation, not an error.
  const auto replay = runCairn(hint);
  INFO(hint << "\n" << replay.err);
  CHECK(replay.exitCode == 1);
  CHECK_THAT(replay.out, Catch::Contains("is blocked"));
}

TEST_CASE("verify --rules alg1 names the variant in text and JSON, and its replay hint keeps it") {
  const auto byDefault = runCairn("verify '" + kDefault + "' --rules alg1");
  CHECK_THAT(byDefault.out, Catch::StartsWith("alg1 (1B) on "));
  const auto a = runCairn("verify '" + kDefault + "' --rules alg1 --variant 1A --json");
  CHECK(nlohmann::json::parse(a.out)["variant"] == "1A");
  const auto row = runCairn("verify '" + kDefault + "' --rules row --json");
  CHECK(nlohmann::json::parse(row.out)["variant"].is_null());
}

TEST_CASE("one glyph alphabet for steps and rounds: no M, no X, '*' only beyond the legend") {
  std::string seen;
  for (std::size_t n = 1; n <= cairn::reports::kLastStepGlyph; ++n) {
    const char g = cairn::reports::stepGlyph(n);
    CHECK(g != 'M');
    CHECK(g != 'X');
    CHECK(g != '*');
    CHECK(seen.find(g) == std::string::npos);
    seen += g;
  }
  CHECK(cairn::reports::stepGlyph(cairn::reports::kLastStepGlyph + 1) == '*');
  CHECK(cairn::reports::stepGlyph(48) != 'M');
  // verify's and plan's legends are the same words.
  const auto v = runCairn("verify '" + kDefault + "' --rules physical");
  CHECK_THAT(v.out, Catch::Contains(cairn::reports::kStepGlyphLegend));
  const auto p = runCairn("plan '" + kDefault + "' --rules row --robots 2 --drop-time-budget 0.05");
  CHECK_THAT(p.out, Catch::Contains(cairn::reports::kStepGlyphLegend));
}

TEST_CASE("plan's first line carries the verdict of the whole plan") {
  const auto p = runCairn("plan '" + kDefault + "' --rules row --robots 2 --drop-time-budget 0.05");
  const std::string first = p.out.substr(0, p.out.find('\n'));
  const std::map<int, std::string> words{{0, "ok"}, {1, "FAILED"}, {3, "incomplete"}};
  REQUIRE(words.count(p.exitCode));
  CHECK_THAT(first, Catch::Contains("robots: " + words.at(p.exitCode) + ": "));
  CHECK_THAT(p.out, Catch::EndsWith("plan: " + words.at(p.exitCode) + "\n"));
}

TEST_CASE("a UTF-8 byte order mark is named, not shown as part of a key") {
  const auto dir = scratchDir("bom");
  const auto path = writeFile(dir / "bom.shape", "\xEF\xBB\xBFname = x\n#M#\n");
  const auto r = runCairn("validate '" + path + "'");
  CHECK(r.exitCode == 2);
  CHECK_THAT(r.err, Catch::Contains(":1:1: the file starts with a UTF-8 byte order mark"));
  CHECK_THAT(r.err, !Catch::Contains("unknown header key"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("messages are grammatical and print ranges readably") {
  const auto dir = scratchDir("grammar");
  const auto path = writeFile(dir / "space.shape", "#M #\n");
  const auto r = runCairn("validate '" + path + "'");
  CHECK(r.exitCode == 2);
  CHECK_THAT(r.err, Catch::Contains("unexpected space"));
  CHECK_THAT(r.err, !Catch::Contains("unexpected a "));
  std::filesystem::remove_all(dir);
  for (const std::string& args : std::vector<std::string>{
           "sweep --time-limit -5", "check-certificate a b --rules row --time-limit -1",
                                 "simulate '" + kDefault + "' --algorithm 1A --snapshot-every 0"}) {
    const auto bad = runCairn(args);
    INFO(args << "\n" << bad.err);
    CHECK(bad.exitCode == 2);
    CHECK(bad.err.size() < 200);
  }
}

TEST_CASE("'-' reads the design from standard input") {
  // runCairn closes stdin, so the pipe is built here.
  const std::string cmd = "'" + std::string(CAIRN_BINARY) + "' validate - < '" + kDefault + "'";
  FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int status = ::pclose(p);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK_THAT(out, Catch::StartsWith("<stdin>: valid"));
}

TEST_CASE("simulate: --force goes ahead on an invalid design; snapshots are named by seed and a "
          "rerun replaces them") {
  const auto dir = scratchDir("sim");
  // A one-cell hole: invalid for every algorithm.
  const auto holed = writeFile(dir / "hole.shape", "###\n#.#\n#M#\n");
  const auto refused = runCairn("simulate '" + holed + "' --algorithm 1B");
  CHECK(refused.exitCode == 1);
  CHECK_THAT(refused.err, Catch::Contains("--force"));
  const auto forced = runCairn("simulate '" + holed + "' --algorithm 1B --force --max-ticks 200");
  CHECK_THAT(forced.err, Catch::Contains("warning"));
  CHECK_THAT(forced.out, Catch::Contains("seed"));

  const auto snaps = dir / "snaps";
  std::filesystem::create_directories(snaps);
  writeFile(snaps / "keep.txt", "not a snapshot");
  REQUIRE(runCairn("simulate '" + kDefault + "' --algorithm 1A --seed 7 --snapshots '" +
                   snaps.string() + "'")
              .exitCode == 0);
  REQUIRE(runCairn("simulate '" + kDefault + "' --algorithm 1A --seed 9 --snapshots '" +
                   snaps.string() + "'")
              .exitCode == 0);
  bool any9 = false, any7 = false, keep = false;
  for (const auto& e : std::filesystem::directory_iterator(snaps)) {
    const std::string name = e.path().filename().string();
    any9 = any9 || name.rfind("seed9-tick", 0) == 0;
    any7 = any7 || name.rfind("seed7-", 0) == 0;
    keep = keep || name == "keep.txt";
  }
  CHECK(any9);
  CHECK_FALSE(any7);
  CHECK(keep);
  std::filesystem::remove_all(dir);
}

TEST_CASE("simulate's JSON carries the end of each run as a name, not only a sentence") {
  const auto r = runCairn("simulate '" + kDefault + "' --algorithm 1A --runs 2 --json");
  REQUIRE(r.exitCode == 0);
  const auto doc = nlohmann::json::parse(r.out);
  for (const auto& run : doc["runs"]) CHECK(run["end"] == "complete");
}

TEST_CASE("the states-per-layer chart measures bars against its own gridlines, axes labelled") {
  using cairn::reports::layerBarHeight;
  // Gridlines at 1, 1e1, 1e2, 1e3 over 160 px: a bar of 10^k states reaches the k-th line.
  CHECK(layerBarHeight(1000, 1000, 160) == Approx(160));
  CHECK(layerBarHeight(100, 1000, 160) == Approx(160.0 * 2 / 3));
  CHECK(layerBarHeight(10, 1000, 160) == Approx(160.0 / 3));
  CHECK(layerBarHeight(0, 1000, 160) == 0);
  const std::string svg = cairn::reports::layerPlotSvg({1, 3, 10, 40, 100, 7});
  CHECK_THAT(svg, Catch::Contains(">1e2</text>"));
  CHECK_THAT(svg, !Catch::Contains(">1e3</text>"));
  CHECK_THAT(svg, Catch::Contains("layer: blocks attached"));
  CHECK_THAT(svg, Catch::Contains("states (log scale)"));
  CHECK_THAT(svg, Catch::Contains(">5</text>"));  // the last layer is labelled
}

TEST_CASE("report: several designs give one page each with the five sections and an index") {
  const auto dir = scratchDir("report");
  const auto holed = writeFile(dir / "holed.shape", "name = holed\n###\n#.#\n#M#\n");
  const auto out = dir / "out";
  const auto r = runCairn("report '" + kDefault + "' '" + holed + "' -o '" + out.string() +
                          "' --runs 1 --no-plan");
  INFO(r.err);
  CHECK(r.exitCode == 1);  // the holed design is invalid, and physical has a counterexample
  for (const char* page : {"default.html", "holed.html"}) {
    const std::string html = cairn::test::slurp((out / page).string());
    for (const char* id : {"validation", "verification", "simulation", "plan", "reproduce"})
      CHECK_THAT(html, Catch::Contains(std::string("id=\"") + id + "\""));
    CHECK_THAT(html, !Catch::Contains("<link"));
  }
  const std::string index = cairn::test::slurp((out / "index.html").string());
  CHECK_THAT(index, Catch::Contains("href=\"default.html\""));
  CHECK_THAT(index, Catch::Contains("href=\"holed.html\""));
  CHECK_THAT(index, Catch::Contains("class=\"sortable\""));
  CHECK_THAT(r.err, Catch::Contains("index.html"));
  // The replay command on the page is the one verify prints.
  const std::string page = cairn::test::slurp((out / "default.html").string());
  CHECK_THAT(page, Catch::Contains("cairn replay "));
  // Several designs without -o DIR is a usage error, before any work.
  CHECK(runCairn("report '" + kDefault + "' '" + holed + "'").exitCode == 2);
  std::filesystem::remove_all(dir);
}

// A square of side n with the marker in the middle of its bottom row.
static std::string squareShape(int n) {
  std::string text = "name = square\n";
  for (int y = 0; y < n; ++y) {
    std::string row(static_cast<std::size_t>(n), '#');
    if (y == n - 1) row[static_cast<std::size_t>(n / 2)] = 'M';
    text += row + "\n";
  }
  return text;
}

// The page's "reproduce" lines, unescaped.
static std::vector<std::string> reproduceLines(const std::string& html) {
  const auto at = html.find("id=\"reproduce\"");
  const auto pre = html.find("<pre>", at), end = html.find("</pre>", pre);
  std::string text = html.substr(pre + 5, end - pre - 5);
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"&quot;", "\""}, {"&#39;", "'"}, {"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}}) {
    for (auto i = text.find(from); i != std::string::npos; i = text.find(from, i + to.size()))
      text.replace(i, from.size(), to);
  }
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

TEST_CASE(
    "report decides each verdict as verify does: a 20 x 20 square proved, planned and reproduced") {
  // Explicit search of the 400-cell square stops at any limit; verify's engine choice proves
  // `row` by induction, and the page must say so, plan under it and print the same command.
  const auto dir = scratchDir("report-size");
  const auto square = writeFile(dir / "sq20.shape", squareShape(20));
  const auto page = dir / "sq20.html";
  const auto r = runCairn("report '" + square + "' --rules row,physical --runs 1 --json -o '" +
                          page.string() + "'");
  INFO(r.err);
  CHECK(r.exitCode == 0);
  const auto doc = nlohmann::json::parse(r.out);
  REQUIRE(doc["verifications"].size() == 2);
  const auto& row = doc["verifications"][0];
  CHECK(row["rules"] == "row");
  CHECK(row["verdict"] == "correct");
  CHECK(row["engine"] == "induction");
  CHECK(row["baseline"] == false);
  CHECK(doc["verifications"][1]["baseline"] == true);
  REQUIRE_FALSE(doc["plan"].is_null());
  const std::string html = cairn::test::slurp(page.string());
  CHECK_THAT(html, Catch::Contains("Engine: <b>induction</b>"));
  CHECK_THAT(html, !Catch::Contains("Not planned"));
  // The build players hold data that the page's script draws, not a picture per frame: the
  // 400-cell page with every section stays small.
  CHECK(html.size() <= 2'000'000);
  CHECK_THAT(html, Catch::Contains("class=\"player drawn\" id=\"build-1B\""));
  CHECK_THAT(html, Catch::Contains("class=\"player drawn\" id=\"trace-1\""));
  // The page's verify line for row prints the page's verdict and engine.
  std::string verifyRow;
  for (const auto& line : reproduceLines(html))
    if (line.rfind("cairn verify ", 0) == 0 && line.find("--rules row") != std::string::npos)
      verifyRow = line;
  REQUIRE_FALSE(verifyRow.empty());
  const auto again = runCairn(verifyRow.substr(std::string("cairn ").size()) + " --json");
  INFO(verifyRow << "\n" << again.out << again.err);
  CHECK(again.exitCode == 0);
  const auto verified = nlohmann::json::parse(again.out);
  CHECK(verified["verdict"] == "correct");
  CHECK(verified["engine"] == "induction");
  std::filesystem::remove_all(dir);
}

// A data attribute of the player `id` on a report page, or "<none>".
static std::string playerData(const std::string& html, const std::string& id,
                              const std::string& name) {
  const auto at = html.find("class=\"player drawn\" id=\"" + id + "\"");
  if (at == std::string::npos) return "<none>";
  const auto end = html.find('>', at);
  const auto key = html.find(" data-" + name + "=\"", at);
  if (key == std::string::npos || key > end) return "<none>";
  const auto from = key + name.size() + 8;
  return html.substr(from, html.find('"', from) - from);
}

static std::vector<std::string> splitOn(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, sep)) parts.push_back(part);
  if (!s.empty() && s.back() == sep) parts.emplace_back();
  return parts;
}

TEST_CASE("report: Alg 2's player carries each frame's face states and every robot's heading") {
  const auto dir = scratchDir("report-faces");
  const auto page = dir / "default.html";
  const auto r = runCairn("report '" + kDefault + "' --rules row --runs 1 --no-plan -o '" +
                          page.string() + "'");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const std::string html = cairn::test::slurp(page.string());
  const auto order = splitOn(playerData(html, "build-2", "order"), ';');
  const auto counts = splitOn(playerData(html, "build-2", "counts"), ',');
  const auto frames = splitOn(playerData(html, "build-2", "faces"), '|');
  REQUIRE(counts.size() > 2);
  REQUIRE(frames.size() == counts.size());
  // The changes of each frame, replayed, give every standing block its four faces.
  std::map<std::size_t, std::string> state;
  std::set<char> seen;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    for (const auto& item : splitOn(frames[f], ';')) {
      if (item.empty()) continue;
      const auto colon = item.find(':');
      REQUIRE(colon != std::string::npos);
      const std::string faces = item.substr(colon + 1);
      REQUIRE(faces.size() == 4);
      for (const char c : faces) {
        CHECK((c >= '0' && c <= '3'));
        seen.insert(c);
      }
      state[std::stoul(item.substr(0, colon))] = faces;
    }
    for (std::size_t k = 0; k < std::stoul(counts[f]); ++k) CHECK(state.count(k) == 1);
  }
  CHECK(seen.size() >= 3);  // states change as the build goes on: not one flat colour
  // The last frame holds the simulator's own face states for the same run (seed 1, 10 robots).
  cairn::planner::SimulationOptions so;
  so.algorithm = cairn::geometry::Algorithm::A2;
  so.robots = 10;
  so.seed = 1;
  so.snapshotEvery = 1;
  cairn::planner::SwarmView last;
  so.snapshot = [&](const cairn::planner::SwarmView& v) { last = v; };
  cairn::planner::simulateRun(cairn::geometry::readShapeFile(kDefault), so);
  REQUIRE(last.faces.size() == last.blocks.size());
  REQUIRE(order.size() == last.blocks.size());
  for (std::size_t i = 0; i < last.blocks.size(); ++i) {
    const std::string cell =
        std::to_string(last.blocks[i].x) + "," + std::to_string(last.blocks[i].y);
    const auto k = static_cast<std::size_t>(std::find(order.begin(), order.end(), cell) -
                                            order.begin());
    REQUIRE(k < order.size());
    std::string want;
    for (const auto f : last.faces[i]) want += static_cast<char>('0' + f);
    INFO("block " << cell);
    CHECK(state[k] == want);
  }
  // Every robot of every frame has a heading (east, north, west, south: 0 to 3), and they vary.
  std::set<std::string> headings;
  for (const auto& frame : splitOn(playerData(html, "build-2", "robots"), '|'))
    for (const auto& robot : splitOn(frame, ';')) {
      if (robot.empty()) continue;
      const auto fields = splitOn(robot, ',');
      REQUIRE(fields.size() == 4);
      CHECK((fields[3] == "0" || fields[3] == "1" || fields[3] == "2" || fields[3] == "3"));
      headings.insert(fields[3]);
    }
  CHECK(headings.size() >= 2);
  // Face states belong to Alg 2 only; its player says what their colours mean.
  CHECK(playerData(html, "build-1A", "faces").empty());
  CHECK_THAT(html, Catch::Contains("Face states (bars along each block's faces)"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("report: a baseline's counterexample is shown as expected and does not fail the report") {
  const auto dir = scratchDir("report-baseline");
  const auto page = dir / "tee.html";
  // physical, adjacent and alg2 all have counterexamples on the demo design (verify says so).
  const auto r =
      runCairn("report '" + kDefault + "' --rules row,physical,adjacent,alg2 --runs 1 --json -o '" +
               page.string() + "'");
  INFO(r.err);
  CHECK(r.exitCode == 0);
  const auto doc = nlohmann::json::parse(r.out);
  REQUIRE(doc["verifications"].size() == 4);
  for (std::size_t k = 1; k < 4; ++k) {
    CHECK(doc["verifications"][k]["verdict"] == "counterexample");
    CHECK(doc["verifications"][k]["baseline"] == true);
  }
  CHECK(doc["plan"]["rules"] == "row");
  const std::string html = cairn::test::slurp(page.string());
  CHECK_THAT(html, Catch::Contains("baseline: expected to fail"));
  CHECK_THAT(html, Catch::Contains("as expected of a baseline"));
  // A baseline alone: still no failure, but nothing to plan under.
  const auto alone = runCairn("report '" + kDefault + "' --rules physical --no-simulate --json");
  CHECK(alone.exitCode == 0);
  CHECK(nlohmann::json::parse(alone.out)["plan"].is_null());
  std::filesystem::remove_all(dir);
}

// The labels of an SVG's `<text x=.. y=..>` elements in one row (the same y), left to right.
static std::vector<std::pair<double, std::string>> labelRow(const std::string& svg, double y) {
  std::vector<std::pair<double, std::string>> row;
  const std::regex text(R"re(<text x="([-0-9.]+)" y="([-0-9.]+)"[^>]*>([^<]*)</text>)re");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), text); it != std::sregex_iterator();
       ++it)
    if (std::stod((*it)[2]) == y) row.emplace_back(std::stod((*it)[1]), (*it)[3]);
  std::sort(row.begin(), row.end());
  return row;
}

// Centred labels at 10-11 px sans-serif, 6.5 px a character at most, need this far apart to
// leave 4 px between them.
static void checkNoOverlap(const std::vector<std::pair<double, std::string>>& row) {
  for (std::size_t i = 1; i < row.size(); ++i) {
    INFO(row[i - 1].second << " at " << row[i - 1].first << ", " << row[i].second << " at "
                           << row[i].first);
    CHECK(row[i].first - row[i - 1].first >=
          (row[i - 1].second.size() + row[i].second.size()) * 6.5 / 2 + 4);
  }
}

TEST_CASE("report: axis labels never overlap, on a wide design and a plot of many layers") {
  // The 208-cell U's box runs from x = -11 to 10: labels of three characters, 21 px apart.
  std::string u = "name = u\n";
  for (int y = 0; y < 20; ++y) {
    std::string row = y < 16 ? "#####..........#####" : "####################";
    if (y == 19) row[10] = 'M';
    u += row + "\n";
  }
  const auto dir = scratchDir("report-labels");
  const auto shape = writeFile(dir / "u.shape", u);
  const auto r = runCairn("report '" + shape + "' --rules row --no-simulate --no-plan");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const auto at = r.out.find("class=\"design\"");
  REQUIRE(at != std::string::npos);
  const std::string figure = r.out.substr(at, r.out.find("</svg>", at) - at);
  const auto top = labelRow(figure, 22);  // the x axis, above the grid
  REQUIRE(top.size() >= 5);
  CHECK(std::find_if(top.begin(), top.end(), [](const auto& l) { return l.second == "0"; }) !=
        top.end());
  checkNoOverlap(top);
  // Bars 3 px wide: the last layer's label must not crowd the regular one before it.
  const auto plot = cairn::reports::layerPlotSvg(std::vector<std::uint64_t>(206, 5));
  const auto axis = labelRow(plot, 174);
  REQUIRE(axis.size() >= 3);
  CHECK(axis.back().second == "205");
  checkNoOverlap(axis);
  std::filesystem::remove_all(dir);
}

TEST_CASE("counterexample pictures: step numbers where they can be read, on hover everywhere") {
  using cairn::geometry::Cell;
  cairn::verifier::Counterexample cx;
  cx.kind = cairn::verifier::Property::DeadEnd;
  cx.violations.push_back({cx.kind, {}});
  // 21 x 21 sites drawn at 21 px: a two-digit step fits its cell, so it is printed.
  const auto small = cairn::geometry::parseShape(squareShape(20), "test");
  for (int x = -9; x <= 9; ++x) cx.trace.push_back({x, 1});
  cx.structure = cx.trace;
  const std::string readable = cairn::reports::counterexampleSvg(small, cx);
  CHECK_THAT(readable, Catch::Contains("<title>19</title>"));
  CHECK_THAT(readable, Catch::Contains(">19</text>"));
  CHECK_THAT(readable, Catch::Contains("numbers: attachment order"));
  // 60 x 60 sites at 7 px: no number could be read; each is the block's tooltip instead.
  const auto large = cairn::geometry::parseShape(squareShape(60), "test");
  cx.trace.clear();
  for (int y = 1; y <= 50; ++y) cx.trace.push_back({0, y});
  cx.structure = cx.trace;
  const std::string hover = cairn::reports::counterexampleSvg(large, cx);
  CHECK_THAT(hover, Catch::Contains("<title>50</title>"));
  CHECK_THAT(hover, !Catch::Contains(">50</text>"));
  CHECK_THAT(hover, Catch::Contains("hover a block"));
}

TEST_CASE("fig7's exit code follows its findings") {
  const auto r = runCairn("fig7 --sizes 4 --runs 1 --algorithms 1A,2");
  INFO(r.out << r.err);
  REQUIRE((r.exitCode == 0 || r.exitCode == 1));
  const bool anyFail = r.out.find("FAIL") != std::string::npos;
  CHECK((r.exitCode == 1) == anyFail);
  if (anyFail) CHECK_THAT(r.err, Catch::Contains("findings"));
}

TEST_CASE("colour on a terminal only: never piped, with NO_COLOR or with --json") {
  if (!terminalsAvailable()) {
    WARN("no pseudo-terminal can be opened here (is /dev/pts mounted?); nothing to run");
    return;
  }
  const std::string hole = "'" + sourcePath("shapes/adversarial/hole-one-cell.shape") + "'";
  const auto tty = runOnTerminal("verify '" + kDefault + "' --rules row");
  CHECK(tty.exitCode == 0);
  CHECK_THAT(tty.out, Catch::Contains("): \x1b[32mcorrect\x1b[0m:"));
  const auto invalid = runOnTerminal("validate " + hole);
  CHECK(invalid.exitCode == 1);
  CHECK_THAT(invalid.out, Catch::Contains(": \x1b[1;31mINVALID\x1b[0m, "));
  // The explanations keep their words plain: only the verdict is painted.
  const auto cx = runOnTerminal("verify '" + kDefault + "' --rules adjacent");
  CHECK_THAT(cx.out, Catch::Contains("): \x1b[1;31mcounterexample\x1b[0m, a blocked site"));
  CHECK_THAT(cx.out, Catch::Contains("so no block can be manoeuvred in"));

  CHECK_FALSE(hasEscape(runOnTerminal("verify '" + kDefault + "' --rules row", "NO_COLOR=1").out));
  CHECK_FALSE(hasEscape(runOnTerminal("validate " + hole, "TERM=dumb").out));
  const auto json = runOnTerminal("verify '" + kDefault + "' --rules row --json");
  CHECK_FALSE(hasEscape(json.out));
  std::string doc = json.out;
  std::erase(doc, '\r');
  CHECK(nlohmann::json::parse(doc)["verdict"] == "correct");
  const auto piped = runCairn("verify '" + kDefault + "' --rules row");
  CHECK_FALSE(hasEscape(piped.out));
  CHECK_FALSE(hasEscape(piped.err));
}

TEST_CASE("progress: one line rewritten in place on a terminal, whole lines in a log") {
  if (!terminalsAvailable()) {
    WARN("no pseudo-terminal can be opened here (is /dev/pts mounted?); nothing to run");
    return;
  }
  // --max-states ends the 7 x 7 square's search after about a second, at the same state
  // whatever the machine.
  const std::string args = "verify '" + sourcePath("shapes/squares-centre/square-07.shape") +
                           "' --rules row --engine explicit --max-states 2000000";
  const auto tty = runOnTerminal(args, "CAIRN_PROGRESS_DELAY=0");
  CHECK(tty.exitCode == 3);
  CHECK_THAT(tty.out, Catch::Contains("\r\x1b[Kcairn verify: layer "));
  CHECK_THAT(tty.out, Catch::Contains(" of at most 48 ["));
  // The live line is erased before the answer, so no stale progress stands beside it.
  CHECK_THAT(tty.out, Catch::Contains("\r\x1b[Krow on "));
  CHECK(tty.out.find("\r\ncairn verify: layer") == std::string::npos);

  ::setenv("CAIRN_PROGRESS_DELAY", "0", 1);
  const auto log = runCairn(args);
  ::unsetenv("CAIRN_PROGRESS_DELAY");
  CHECK_THAT(log.err, Catch::Contains("cairn verify: layer "));
  CHECK(log.err.find('\r') == std::string::npos);
  CHECK_FALSE(hasEscape(log.err));
  // Without CAIRN_PROGRESS_DELAY a run this short shows no progress at all.
  const auto quiet = runCairn("verify '" + kDefault + "' --rules row");
  CHECK(quiet.err.empty());
}

TEST_CASE("verify says early when the search cannot finish, and what to try instead") {
  const auto big = runCairn("verify '" + sourcePath("shapes/squares-centre/square-12.shape") +
                            "' --rules row --engine explicit --max-states 1500000");
  CHECK(big.exitCode == 3);
  CHECK_THAT(big.err, Catch::Contains("cairn: warning: the search is estimated to need at least "));
  CHECK_THAT(big.err, Catch::Contains("of at most 143 layers); it will probably stop at "
                                      "--max-states 1500000 without an answer"));
  CHECK_THAT(big.err, Catch::Contains("try --engine induction or --engine pdr, or --symmetry\n"));
  // --symmetry is offered only where it would reduce the search: 1B's walks have a direction,
  // and the centre-marker square has no symmetry that alg1 respects.
  const auto chiral = runCairn("verify '" + sourcePath("shapes/squares-centre/square-12.shape") +
                               "' --rules alg1 --variant 1B --engine explicit --max-states 1500000");
  CHECK(chiral.exitCode == 3);
  CHECK_THAT(chiral.err, Catch::Contains("it will probably stop at --max-states 1500000"));
  CHECK(chiral.err.find("--symmetry") == std::string::npos);
  // One that does finish within its limit is not warned about.
  const auto fits = runCairn("verify '" + sourcePath("shapes/squares-centre/square-06.shape") +
                             "' --rules row --engine explicit --max-states 800000");
  CHECK(fits.exitCode == 0);
  CHECK(fits.err.find("estimated") == std::string::npos);
}

TEST_CASE("validate --robot judges the design by the robot plan uses; plan warns first") {
  const std::string notch = "'" + sourcePath("shapes/adversarial/notch-2-wide.shape") + "'";
  const auto narrow = runCairn("validate " + notch);
  CHECK(narrow.exitCode == 0);
  CHECK_THAT(narrow.out, Catch::Contains("robot width 1 (clearance 2)"));
  const auto er1 = runCairn("validate " + notch + " --robot default");
  CHECK(er1.exitCode == 1);
  CHECK_THAT(er1.out, Catch::Contains("robot width 1.5 (clearance 3)"));
  const auto dir = scratchDir("robot");
  const std::string slim =
      writeFile(dir / "slim.json", R"({"base_width": 0.8, "gripper_mode": "overhead"})");
  const std::string planar =
      writeFile(dir / "planar.json", R"({"base_width": 0.8, "gripper_mode": "planar"})");
  CHECK_THAT(runCairn("validate " + notch + " --robot '" + slim + "'").out,
             Catch::Contains("robot width 0.8 (clearance 1.6)"));
  // The planar gripper holds the block at floor level: the block's width passes too.
  CHECK_THAT(runCairn("validate " + notch + " --robot '" + planar + "'").out,
             Catch::Contains("robot width 1 (clearance 2)"));
  CHECK(runCairn("validate " + notch + " --robot default --robot-width 1").exitCode == 2);

  const auto plan = runCairn("plan " + notch + " --drop-time-budget 0.2");
  CHECK_THAT(plan.err, Catch::Contains("notch-2-wide.shape is not a valid design for a robot 1.5 "
                                       "blocks wide (narrow-concavity"));
  CHECK_THAT(plan.err, Catch::Contains("see `cairn validate --robot`); planning it anyway"));
  CHECK(runCairn("plan " + notch + " --robot '" + slim + "' --drop-time-budget 0.2")
            .err.find("not a valid design") == std::string::npos);
}

TEST_CASE("plan: out of time is incomplete (exit 3), shown impossible is FAILED (exit 1)") {
  // A drop budget far too small for RRTConnect to find any path: nothing is shown impossible.
  const auto slow = runCairn("plan '" + kDefault + "' --drop-time-budget 0.000001");
  CHECK(slow.exitCode == 3);
  CHECK_THAT(slow.out, Catch::Contains("under row with 1 robot: incomplete: "));
  CHECK_THAT(slow.out, Catch::Contains("a larger budget may find it\nplan: incomplete\n"));
  const auto slowJson =
      nlohmann::json::parse(runCairn("plan '" + kDefault + "' --drop-time-budget 0.000001 --json").out);
  CHECK(slowJson["outcome"] == "out-of-budget");
  CHECK(slowJson["ok"] == false);

  // alg2 read literally dead-ends on the L-tromino, and the exact search proves it.
  const auto dir = scratchDir("plan");
  const std::string tromino = writeFile(dir / "l.shape", "##\nM.\n");
  const auto dead = runCairn("plan '" + tromino + "' --rules alg2");
  CHECK(dead.exitCode == 1);
  CHECK_THAT(dead.out, Catch::Contains(": FAILED: no complete order"));
  CHECK_THAT(dead.out, Catch::EndsWith("plan: FAILED\n"));
  CHECK(nlohmann::json::parse(runCairn("plan '" + tromino + "' --rules alg2 --json").out)["outcome"] ==
        "failed");
  const auto fine = nlohmann::json::parse(runCairn("plan '" + kDefault + "' --json").out);
  CHECK(fine["outcome"] == (fine["ok"] == true ? "ok" : "out-of-budget"));
}

TEST_CASE("simulate and robot-level verify repeat validation's warnings") {
  // An interior marker is only a warning for 1B, but robots do get lost: the run must say so.
  const std::string interior = sourcePath("shapes/adversarial/marker-interior-1b.shape");
  const auto sim = runCairn("simulate '" + interior + "' --algorithm 1B --robots 3 --runs 1");
  CHECK(sim.exitCode == 0);
  CHECK_THAT(sim.err, Catch::Contains("get lost"));
  CHECK_THAT(sim.err, Catch::Contains("(marker-interior)\n"));
  const auto robots = runCairn("verify '" + interior + "' --robots 1 --algorithm 1B");
  CHECK_THAT(robots.err, Catch::Contains("(marker-interior)\n"));
  // A boundary marker draws no warning.
  const auto quiet = runCairn("simulate '" + kDefault + "' --algorithm 1B --robots 3 --runs 1");
  CHECK(quiet.err.find("warning") == std::string::npos);
}

TEST_CASE("fig7's progress timings are rounded for a person") {
  ::setenv("CAIRN_PROGRESS_DELAY", "0", 1);
  const auto r = runCairn("fig7 --sizes 3 --runs 2 --algorithms 1A");
  ::unsetenv("CAIRN_PROGRESS_DELAY");
  CHECK(r.exitCode == 0);
  const auto at = r.err.find("2 runs in ");
  REQUIRE(at != std::string::npos);
  const std::string rest = r.err.substr(at + 10, r.err.find('\n', at) - at - 10);
  // Never a raw double such as 0.000361167 or 5.17e-05.
  INFO(rest);
  CHECK(std::regex_match(rest, std::regex("under 1 ms|[0-9]+ ms|[0-9]+\\.[0-9]{2} s")));
}

TEST_CASE("a symbolic proof's frame count agrees with its noun") {
  // PDR proves the 2 x 2 square at its first frame: "1 frame", never "1 frames".
  const auto r = runCairn("verify '" + sourcePath("shapes/paper/square-02.shape") +
                          "' --rules row --engine pdr");
  CHECK(r.exitCode == 0);
  CHECK_THAT(r.out, Catch::Contains("engine pdr, 1 frame, "));
}

TEST_CASE("a limit bounds the engines auto chooses; an option of explicit search says it chose") {
  const std::string big = "'" + sourcePath("shapes/paper/square-20.shape") + "'";
  // --max-memory binds every engine: auto still proves the 400-cell square symbolically.
  const auto bound = runCairn("verify " + big + " --rules row --max-memory 3G --json");
  CHECK(bound.exitCode == 0);
  CHECK(nlohmann::json::parse(bound.out)["engine"] != "explicit");
  // --max-states counts explicit states: auto searches explicitly, and says why on stderr.
  const auto states = runCairn("verify " + big + " --rules row --max-states 1000 --json");
  CHECK(states.exitCode == 3);
  CHECK(nlohmann::json::parse(states.out)["engine"] == "explicit");
  CHECK_THAT(states.err, Catch::Contains("are options of explicit search, so --engine auto "
                                         "searches explicitly here"));
  // Where auto would search explicitly anyway, nothing is said.
  const auto small = runCairn("verify '" + kDefault + "' --rules row --max-states 1000");
  CHECK(small.err.find("options of explicit search") == std::string::npos);
}

TEST_CASE("hints name the binary as it was run: its path, or cairn when found on PATH") {
  const std::string physical = " verify '" + kDefault + "' --rules physical";
  const auto byPath = runCairn(physical);
  CHECK_THAT(byPath.out, Catch::Contains("replay it: " + std::string(CAIRN_BINARY) + " replay "));
  // Run by its name from PATH: the hint says cairn, as a user who installed it types.
  const std::string dir = std::filesystem::path(CAIRN_BINARY).parent_path().string();
  const std::string out = std::filesystem::temp_directory_path() / "cairn_test_byname.out";
  const std::string cmd =
      "PATH='" + dir + "':\"$PATH\" cairn" + physical + " >'" + out + "' 2>/dev/null";
  CHECK(WEXITSTATUS(std::system(cmd.c_str())) == 1);
  const std::string byName = cairn::test::slurp(out);
  std::remove(out.c_str());
  CHECK_THAT(byName, Catch::Contains("\nreplay it: cairn replay " + kDefault + " "));
}
