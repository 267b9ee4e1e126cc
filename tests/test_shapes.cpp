// The shape library (shapes/) against the validator and the parser. Every file carries its own
// expected answer in its header comments (STYLE: test data carries its own expected answer):
//
//   ; expect: valid                      or  ; expect: kind1, kind2   (the failure kinds, exactly)
//   ; algorithm: 1A                      optional: validate with that algorithm's marker checks
//   ; expect-warnings: marker-interior   optional: the warning kinds, exactly ("none" for none)
//   ; hole-cells: 12                     optional: how many cells all `hole` problems cover together
//   ; narrowest: 1                       optional: the narrowestWidth of every narrow-concavity
//
// Files under shapes/invalid-input/ must be rejected by the parser instead; they carry
//   ; error: LINE:COLUMN: a substring of the message
// or, when the file cannot hold a comment (the empty file, a byte-order mark before the first
// line), the same line in a sidecar file `<name>.shape.expect`.

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/Algorithm.h"
#include "geometry/InputError.h"
#include "geometry/ShapeParser.h"
#include "geometry/Validation.h"
#include "tests/CliRunner.h"

namespace fs = std::filesystem;
using namespace cairn::geometry;
using cairn::InputError;
using cairn::test::runCairn;
using cairn::test::sourcePath;

namespace {

const fs::path kShapes = fs::path(CAIRN_SOURCE_DIR) / "shapes";
const fs::path kInvalid = kShapes / "invalid-input";

const std::set<std::string> kFailureKinds = {"empty", "disconnected", "hole", "narrow-concavity",
                                             "marker-edge"};
const std::set<std::string> kWarningKinds = {"marker-interior"};

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// "a, b" -> {a, b}; "valid" and "none" -> {}. `alone` is set to false when "valid" or "none"
// stands beside other kinds, which would be a contradiction in the file's header.
std::set<std::string> kindList(const std::string& text, bool* alone = nullptr) {
  std::set<std::string> out;
  std::stringstream in(text);
  std::string item;
  bool sawNone = false;
  while (std::getline(in, item, ',')) {
    item = trim(item);
    if (item == "valid" || item == "none")
      sawNone = true;
    else if (!item.empty())
      out.insert(item);
  }
  if (alone) *alone = !(sawNone && !out.empty());
  return out;
}

std::string join(const std::set<std::string>& kinds) {
  if (kinds.empty()) return "(none)";
  std::string s;
  for (const auto& k : kinds) s += (s.empty() ? "" : ", ") + k;
  return s;
}

// What a library file says about itself; `errors` lists malformed expectation lines, so a typo
// in a header fails the test instead of silently weakening it.
struct Expectation {
  std::optional<std::set<std::string>> kinds;
  std::optional<std::set<std::string>> warnings;
  std::optional<Algorithm> algorithm;
  std::optional<std::size_t> holeCells;
  std::optional<double> narrowest;
  std::vector<std::string> errors;
};

std::optional<std::string> valueOf(const std::string& comment, const std::string& key) {
  if (comment.rfind(key + ":", 0) != 0) return std::nullopt;
  return trim(comment.substr(key.size() + 1));
}

Expectation readExpectation(const std::string& text) {
  Expectation e;
  for (const std::string& c : readShapeComments(text)) {
    if (auto v = valueOf(c, "expect")) {
      if (e.kinds) e.errors.push_back("`; expect:` given twice");
      bool alone = true;
      e.kinds = kindList(*v, &alone);
      if (*v != "valid" && e.kinds->empty()) e.errors.push_back("empty `; expect:` list");
      if (!alone) e.errors.push_back("`valid` mixed with failure kinds in `; expect:`");
      for (const auto& k : *e.kinds)
        if (!kFailureKinds.count(k)) e.errors.push_back("unknown failure kind '" + k + "'");
    } else if (auto v = valueOf(c, "expect-warnings")) {
      bool alone = true;
      e.warnings = kindList(*v, &alone);
      if (!alone) e.errors.push_back("`none` mixed with warning kinds in `; expect-warnings:`");
      for (const auto& k : *e.warnings)
        if (!kWarningKinds.count(k)) e.errors.push_back("unknown warning kind '" + k + "'");
    } else if (auto v = valueOf(c, "algorithm")) {
      e.algorithm = parseAlgorithm(*v);
      if (!e.algorithm) e.errors.push_back("unknown algorithm '" + *v + "'");
    } else if (auto v = valueOf(c, "hole-cells")) {
      e.holeCells = std::stoul(*v);
    } else if (auto v = valueOf(c, "narrowest")) {
      e.narrowest = std::stod(*v);
    }
  }
  return e;
}

std::vector<fs::path> libraryShapes() {
  std::vector<fs::path> out;
  for (auto it = fs::recursive_directory_iterator(kShapes); it != fs::recursive_directory_iterator();
       ++it) {
    if (it->is_directory() && it->path() == kInvalid) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file() && it->path().extension() == ".shape") out.push_back(it->path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::size_t countShapes(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().extension() == ".shape") ++n;
  return n;
}

std::set<std::string> kindsOf(const std::vector<Problem>& problems) {
  std::set<std::string> out;
  for (const auto& p : problems) out.insert(p.kind);
  return out;
}

std::set<Cell> cellsOfKind(const std::vector<Problem>& problems, const std::string& kind) {
  std::set<Cell> out;
  for (const auto& p : problems)
    if (p.kind == kind) out.insert(p.cells.begin(), p.cells.end());
  return out;
}

std::string relativeName(const fs::path& p) { return fs::relative(p, kShapes).generic_string(); }

// Runs validate() on one file and checks it against the file's own header.
void checkLibraryShape(const fs::path& path) {
  const std::string text = readBytes(path);
  const Expectation e = readExpectation(text);
  for (const auto& err : e.errors) FAIL_CHECK(relativeName(path) << ": " << err);
  if (!e.kinds) FAIL(relativeName(path) << " has no `; expect:` line");

  ShapeMap shape;
  try {
    shape = parseShape(text, path.string());
  } catch (const InputError& err) {
    FAIL(relativeName(path) << " does not parse: " << err.what());
  }
  ValidationOptions options;
  options.algorithm = e.algorithm;
  const ValidationReport report = validate(shape, options);

  INFO(relativeName(path) << ": expected " << join(*e.kinds) << ", got "
                          << join(kindsOf(report.problems)) << "; warnings "
                          << join(kindsOf(report.warnings)));
  CHECK(kindsOf(report.problems) == *e.kinds);
  CHECK(report.valid == e.kinds->empty());
  CHECK(report.cells == shape.size());
  if (e.warnings) CHECK(kindsOf(report.warnings) == *e.warnings);
  for (const auto& p : report.problems) {
    INFO("problem " << p.kind << ": " << p.message);
    CHECK_FALSE(p.message.empty());
    if (p.kind != "empty") CHECK_FALSE(p.cells.empty());
  }
  for (const auto& w : report.warnings) CHECK_FALSE(w.message.empty());
  if (e.holeCells) CHECK(cellsOfKind(report.problems, "hole").size() == *e.holeCells);
  if (e.narrowest) {
    for (const auto& p : report.problems) {
      if (p.kind != "narrow-concavity") continue;
      INFO("narrow-concavity: " << p.message);
      CHECK(p.narrowestWidth == Approx(*e.narrowest));
    }
  }
}

}  // namespace

TEST_CASE("the shape library holds the paper's shapes and at least 40 adversarial ones",
          "[shapes]") {
  for (int side = 2; side <= 20; ++side) {
    const std::string name = "paper/square-" + std::string(side < 10 ? "0" : "") +
                             std::to_string(side) + ".shape";
    INFO(name);
    CHECK(fs::is_regular_file(kShapes / name));
  }
  for (const char* name : {"default.shape", "paper/fig3-corner-12x8.shape",
                           "paper/fig6-centre-13x9.shape", "paper/fig5.shape"}) {
    INFO(name);
    CHECK(fs::is_regular_file(kShapes / name));
  }
  CHECK(countShapes(kShapes / "adversarial") >= 40);
  CHECK(countShapes(kInvalid) >= 10);
}

TEST_CASE("every library shape gives exactly the problems its header expects", "[shapes]") {
  const std::vector<fs::path> files = libraryShapes();
  REQUIRE(files.size() >= 80);
  for (const fs::path& path : files) {
    DYNAMIC_SECTION(relativeName(path)) { checkLibraryShape(path); }
  }
}

// The adversarial shapes are the hardest small designs there are for the clearance test, so the
// exact (CGAL) path must agree with the grid path on every one whose clearance is an integer:
// the same kinds and the same narrow cells.
TEST_CASE("the exact clearance path agrees with the grid path on the adversarial shapes",
          "[shapes][clearance]") {
  std::size_t compared = 0;
  for (const fs::path& path : libraryShapes()) {
    if (path.parent_path().filename() != "adversarial") continue;
    const ShapeMap shape = readShapeFile(path.string());
    const double c = 2 * shape.robotWidth();
    if (c != static_cast<double>(static_cast<long long>(c))) continue;
    DYNAMIC_SECTION(relativeName(path)) {
      ValidationOptions grid, exact;
      grid.clearance = ClearanceMethod::Grid;
      exact.clearance = ClearanceMethod::Exact;
      const ValidationReport g = validate(shape, grid), x = validate(shape, exact);
      CHECK(kindsOf(x.problems) == kindsOf(g.problems));
      CHECK(cellsOfKind(x.problems, "narrow-concavity") == cellsOfKind(g.problems, "narrow-concavity"));
    }
    ++compared;
  }
  CHECK(compared >= 60);
}

TEST_CASE("the demo shape is small enough to verify exhaustively", "[shapes]") {
  const ShapeMap shape = readShapeFile((kShapes / "default.shape").string());
  CHECK(shape.size() >= 12);
  CHECK(shape.size() <= 20);
  CHECK(validate(shape).valid);
}

TEST_CASE("generated designs: the empty design and 1000 x 1000 blocks", "[shapes]") {
  SECTION("a ShapeMap without cells is `empty` and nothing else") {
    const ValidationReport report = validate(ShapeMap{});
    CHECK(kindsOf(report.problems) == std::set<std::string>{"empty"});
    CHECK_FALSE(report.valid);
    CHECK(report.cells == 0);
  }

  // Rows are generated as shape text, so the parser is exercised at the same scale.
  constexpr int kSide = 1000;
  std::vector<std::string> rows(kSide, std::string(kSide, '#'));
  rows[0][0] = 'M';
  const auto text = [&] {
    std::string t = "name = big\n";
    for (const auto& r : rows) t += r + "\n";
    return t;
  };

  SECTION("the full square is valid") {
    const ShapeMap shape = parseShape(text(), "big.shape");
    REQUIRE(shape.size() == 1000000u);
    const ValidationReport report = validate(shape);
    CHECK(report.valid);
    CHECK(report.problems.empty());
    CHECK(report.cells == 1000000u);
  }

  SECTION("with holes, a 1-wide notch and a 2-wide notch it has exactly holes and one narrow notch") {
    // Holes: two single cells and a 3 x 3 room, far from every edge: 11 hole cells.
    rows[100][100] = '.';
    rows[500][500] = '.';
    for (int r = 700; r < 703; ++r)
      for (int c = 200; c < 203; ++c) rows[r][c] = '.';
    // A 1-wide notch 5 deep from the top edge at x=300 (fails), a 2-wide one 10 deep at x=600 (fine),
    // and a 2-wide notch from the south edge (fine).
    for (int r = 0; r < 5; ++r) rows[r][300] = '.';
    for (int r = 0; r < 10; ++r) rows[r][600] = rows[r][601] = '.';
    for (int r = 990; r < kSide; ++r) rows[r][800] = rows[r][801] = '.';
    const ShapeMap shape = parseShape(text(), "big.shape");
    REQUIRE(shape.size() == 1000000u - 11 - 5 - 20 - 20);
    const ValidationReport report = validate(shape);
    CHECK(kindsOf(report.problems) == std::set<std::string>{"hole", "narrow-concavity"});
    CHECK(cellsOfKind(report.problems, "hole").size() == 11);
    CHECK(std::count_if(report.problems.begin(), report.problems.end(),
                        [](const Problem& p) { return p.kind == "hole"; }) == 3);
    const std::set<Cell> narrow = cellsOfKind(report.problems, "narrow-concavity");
    CHECK(narrow == std::set<Cell>{{300, 0}, {300, -1}, {300, -2}, {300, -3}, {300, -4}});
  }
}

namespace {

struct ErrorExpectation {
  int line = -1, column = -1;
  std::string substring;
};

// "error: 3:2: text" -> {3, 2, "text"}; nullopt when the comments hold no such line.
std::optional<ErrorExpectation> readErrorExpectation(const std::string& text) {
  for (const std::string& c : readShapeComments(text)) {
    auto v = valueOf(c, "error");
    if (!v) continue;
    ErrorExpectation e;
    const auto colon1 = v->find(':'), colon2 = v->find(':', colon1 + 1);
    if (colon1 == std::string::npos || colon2 == std::string::npos) return std::nullopt;
    e.line = std::stoi(v->substr(0, colon1));
    e.column = std::stoi(v->substr(colon1 + 1, colon2 - colon1 - 1));
    e.substring = trim(v->substr(colon2 + 1));
    return e;
  }
  return std::nullopt;
}

}  // namespace

TEST_CASE("every invalid-input file is rejected at the expected line and column", "[shapes]") {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kInvalid))
    if (entry.is_regular_file() && entry.path().extension() == ".shape") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() >= 10);
  for (const fs::path& path : files) {
    DYNAMIC_SECTION(relativeName(path)) {
      const fs::path sidecar = path.string() + ".expect";
      const auto expected =
          readErrorExpectation(readBytes(fs::exists(sidecar) ? sidecar : path));
      if (!expected) FAIL(relativeName(path) << " has no `; error: LINE:COLUMN: text` line");
      try {
        const ShapeMap shape = readShapeFile(path.string());
        FAIL(relativeName(path) << " parsed, with " << shape.size() << " cells");
      } catch (const InputError& err) {
        INFO(relativeName(path) << ": " << err.what());
        CHECK(err.file() == path.string());
        CHECK(err.line() == expected->line);
        CHECK(err.column() == expected->column);
        CHECK_THAT(err.message(), Catch::Contains(expected->substring));
      }
    }
  }

  SECTION("a grid line of 5001 columns is refused at column 5001") {
    const std::string text = "M" + std::string(5000, '#') + "\n";
    try {
      parseShape(text, "wide.shape");
      FAIL("a 5001-column grid line parsed");
    } catch (const InputError& err) {
      CHECK(err.line() == 1);
      CHECK(err.column() == 5001);
      CHECK_THAT(err.message(), Catch::Contains("longer than the limit of 5000 columns"));
    }
  }

  SECTION("a directory and a missing file are errors of the whole file") {
    try {
      readShapeFile(kInvalid.string());
      FAIL("a directory parsed");
    } catch (const InputError& err) {
      CHECK(err.line() == 0);
      CHECK_THAT(err.message(), Catch::Contains("is a directory"));
    }
    try {
      readShapeFile((kInvalid / "no-such-file.shape").string());
      FAIL("a missing file parsed");
    } catch (const InputError& err) {
      CHECK(err.line() == 0);
      CHECK_THAT(err.message(), Catch::Contains("no such file"));
    }
  }
}

namespace {

// The JSON problems of `cairn validate --json` must be the library's own, message for message.
void checkJsonProblems(const nlohmann::json& list, const std::vector<Problem>& expected) {
  REQUIRE(list.is_array());
  REQUIRE(list.size() == expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto& j = list[i];
    CHECK(j.at("kind").get<std::string>() == expected[i].kind);
    CHECK(j.at("message").get<std::string>() == expected[i].message);
    std::vector<Cell> cells;
    for (const auto& xy : j.at("cells")) {
      REQUIRE(xy.size() == 2);
      cells.push_back({xy[0].get<int>(), xy[1].get<int>()});
    }
    CHECK(cells == expected[i].cells);
  }
}

nlohmann::json parseJson(const std::string& out) {
  try {
    return nlohmann::json::parse(out);
  } catch (const nlohmann::json::parse_error& e) {
    FAIL("stdout is not one JSON document (" << e.what() << "):\n" << out);
  }
  return {};
}

}  // namespace

TEST_CASE("cairn validate --json on library files: exit codes and SPEC 4 fields", "[shapes][cli]") {
  SECTION("a one-cell hole: exit 1, one hole problem at (1, -1)") {
    const auto r = runCairn("validate '" + sourcePath("shapes/adversarial/hole-one-cell.shape") +
                            "' --json");
    INFO(r.err);
    REQUIRE(r.exitCode == 1);
    const auto doc = parseJson(r.out);
    CHECK(doc.at("valid") == false);
    CHECK(doc.at("cells") == 8);
    REQUIRE(doc.at("problems").size() == 1);
    CHECK(doc["problems"][0].at("kind") == "hole");
    CHECK(doc["problems"][0].at("cells") == nlohmann::json::parse("[[1, -1]]"));
    CHECK(doc.at("warnings").empty());
    const auto report =
        validate(readShapeFile(sourcePath("shapes/adversarial/hole-one-cell.shape")));
    checkJsonProblems(doc["problems"], report.problems);
  }

  SECTION("the demo shape: exit 0, valid, no problems") {
    const auto r = runCairn("validate '" + sourcePath("shapes/default.shape") + "' --json");
    INFO(r.err);
    REQUIRE(r.exitCode == 0);
    const auto doc = parseJson(r.out);
    CHECK(doc.at("valid") == true);
    CHECK(doc.at("cells") == 16);
    CHECK(doc.at("problems").empty());
    CHECK(doc.at("warnings").is_array());
  }

  SECTION("two kinds at once: the CLI reports what validate() reports") {
    const std::string file = sourcePath("shapes/adversarial/checkerboard-5x5.shape");
    const auto r = runCairn("validate '" + file + "' --json");
    INFO(r.err);
    REQUIRE(r.exitCode == 1);
    const auto doc = parseJson(r.out);
    CHECK(doc.at("valid") == false);
    CHECK(doc.at("cells") == 13);
    checkJsonProblems(doc.at("problems"), validate(readShapeFile(file)).problems);
  }

  SECTION("an interior marker under --algorithm 1B: a warning, still exit 0") {
    const auto r = runCairn("validate '" +
                            sourcePath("shapes/adversarial/marker-interior-1b.shape") +
                            "' --json --algorithm 1B");
    INFO(r.err);
    REQUIRE(r.exitCode == 0);
    const auto doc = parseJson(r.out);
    CHECK(doc.at("valid") == true);
    CHECK(doc.at("problems").empty());
    REQUIRE(doc.at("warnings").size() == 1);
    CHECK(doc["warnings"][0].at("kind") == "marker-interior");
    CHECK(doc["warnings"][0].at("cells") == nlohmann::json::parse("[[0, 0]]"));
  }

  SECTION("--algorithm 1A turns an inward distinct edge into a failure") {
    const std::string file = sourcePath("shapes/adversarial/marker-edge-inward-no-algorithm.shape");
    CHECK(runCairn("validate '" + file + "' --json").exitCode == 0);
    const auto r = runCairn("validate '" + file + "' --json --algorithm 1A");
    INFO(r.err);
    REQUIRE(r.exitCode == 1);
    const auto doc = parseJson(r.out);
    REQUIRE(doc.at("problems").size() == 1);
    CHECK(doc["problems"][0].at("kind") == "marker-edge");
  }

  SECTION("--robot-width overrides the file: a 1-wide notch passes for 0.5, a 2-wide fails for 1.5") {
    CHECK(runCairn("validate '" + sourcePath("shapes/adversarial/notch-1-wide.shape") +
                   "' --json --robot-width 0.5")
              .exitCode == 0);
    const auto r = runCairn("validate '" + sourcePath("shapes/adversarial/notch-2-wide.shape") +
                            "' --json --robot-width 1.5");
    INFO(r.err);
    REQUIRE(r.exitCode == 1);
    CHECK(parseJson(r.out).at("problems")[0].at("kind") == "narrow-concavity");
  }

  SECTION("bad input: exit 2 with the file, line and column on stderr") {
    const std::string file = sourcePath("shapes/invalid-input/two-markers.shape");
    const auto r = runCairn("validate '" + file + "' --json");
    CHECK(r.exitCode == 2);
    CHECK_THAT(r.err, Catch::Contains(file + ":3:3: a second marker 'M'"));

    const auto dir = runCairn("validate '" + sourcePath("shapes/adversarial") + "' --json");
    CHECK(dir.exitCode == 2);
    CHECK_THAT(dir.err, Catch::Contains("is a directory"));

    const auto missing = runCairn("validate '" + sourcePath("shapes/no-such.shape") + "' --json");
    CHECK(missing.exitCode == 2);
    CHECK_THAT(missing.err, Catch::Contains("no such file"));

    const auto empty = runCairn("validate '" + sourcePath("shapes/invalid-input/empty.shape") + "'");
    CHECK(empty.exitCode == 2);
    CHECK_THAT(empty.err, Catch::Contains(":1:1: empty file"));
  }
}
