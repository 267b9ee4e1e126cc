// The command line as a user meets it: exit codes of SPEC §4, one clear message for bad input,
// and nothing on stdout when the input is rejected.

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/CliRunner.h"

using cairn::test::runCairn;

namespace {

// A scratch file holding `bytes`, removed with the object.
struct TempShape {
  std::string path;
  explicit TempShape(const std::string& bytes, const std::string& name = "t.shape") {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("cairn_cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++));
    std::filesystem::create_directories(dir);
    path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
  }
  ~TempShape() { std::filesystem::remove_all(std::filesystem::path(path).parent_path()); }
  static int& counter() {
    static int n = 0;
    return n;
  }
};

// Exit 2, exactly one line on stderr naming the file and containing `fragment`, and on stdout
// nothing, or under --json only SPEC §4.1's error document.
void requireInputError(const std::string& args, const std::string& location,
                       const std::string& fragment) {
  const auto r = runCairn(args);
  INFO("cairn " << args << "\nstderr: " << r.err);
  CHECK(r.exitCode == 2);
  if (args.find("--json") == std::string::npos) {
    CHECK(r.out.empty());
  } else {
    const auto doc = nlohmann::json::parse(r.out);
    CHECK(doc.size() == 1);
    CHECK(doc["error"]["kind"] == "input");
    CHECK_THAT(doc["error"]["message"].get<std::string>(), Catch::Contains(fragment));
  }
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_THAT(r.err, Catch::StartsWith("cairn: " + location));
  CHECK_THAT(r.err, Catch::Contains(fragment));
}

}  // namespace

TEST_CASE("validate: a valid design exits 0 and draws the grid") {
  TempShape s("name = bar\n#M##\n");
  const auto r = runCairn("validate " + s.path);
  CHECK(r.exitCode == 0);
  CHECK_THAT(r.out, Catch::Contains(s.path + ": valid, 4 cells (4 x 1)"));
  CHECK_THAT(r.out, Catch::Contains(" 0 .#M##."));
}

TEST_CASE("validate --json prints exactly one document with SPEC's fields") {
  TempShape s("###\n#.#\n#M#\n");
  const auto r = runCairn("validate --json " + s.path);
  CHECK(r.exitCode == 1);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["valid"] == false);
  CHECK(j["cells"] == 8);
  REQUIRE(j["problems"].is_array());
  bool hole = false;
  for (const auto& p : j["problems"]) {
    CHECK(p.contains("kind"));
    CHECK(p.contains("message"));
    CHECK(p["cells"].is_array());
    if (p["kind"] == "hole") {
      hole = true;
      CHECK(p["cells"] == nlohmann::json::parse("[[0, 1]]"));
    }
  }
  CHECK(hole);
  CHECK(j["warnings"].is_array());
}

TEST_CASE("validate with several files: one document, exit 1 if any fails") {
  TempShape a("#M#\n"), b("#.#\n#M#\n###\n#.#\n", "b.shape");
  const auto r = runCairn("validate --json " + a.path + " " + b.path);
  CHECK(r.exitCode == 1);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["valid"] == false);
  REQUIRE(j["files"].size() == 2);
  CHECK(j["files"][0]["valid"] == true);
  CHECK(j["files"][1]["valid"] == false);
}

TEST_CASE("bad input: exit 2, one message naming file, line and column, no output") {
  SECTION("empty file") {
    TempShape s("");
    requireInputError("validate " + s.path, s.path + ":1:1: ", "empty file");
  }
  SECTION("no marker") {
    TempShape s("###\n");
    requireInputError("validate --json " + s.path, s.path + ":1:1: ", "no marker");
  }
  SECTION("two markers") {
    TempShape s("M#M\n");
    requireInputError("validate " + s.path, s.path + ":1:3: ", "second marker");
  }
  SECTION("unknown character") {
    TempShape s("M#\n#?\n");
    requireInputError("validate " + s.path, s.path + ":2:2: ", "unexpected '?'");
  }
  SECTION("unknown header key") {
    TempShape s("size = 3\nM\n");
    requireInputError("validate " + s.path, s.path + ":1:1: ", "unknown header key 'size'");
  }
  SECTION("a value that is not a number") {
    TempShape s("robot-width = wide\nM\n");
    requireInputError("validate " + s.path, s.path + ":1:15: ", "expected a positive number");
  }
  SECTION("a non-UTF-8 byte") {
    TempShape s("; \xfe\nM\n");
    requireInputError("validate " + s.path, s.path + ":1:3: ", "not valid UTF-8");
  }
  SECTION("a directory instead of a file") {
    requireInputError("validate /tmp", "/tmp: ", "is a directory");
  }
  SECTION("a missing file") {
    requireInputError("validate /nonexistent.shape", "/nonexistent.shape: ", "no such file");
  }
  SECTION("a bad file among good ones prints nothing at all") {
    TempShape good("M#\n"), bad("M#\n##x\n", "bad.shape");
    requireInputError("validate " + good.path + " " + bad.path, bad.path + ":2:3: ", "unexpected 'x'");
  }
}

TEST_CASE("usage errors exit 2") {
  CHECK(runCairn("").exitCode == 2);
  CHECK(runCairn("frobnicate").exitCode == 2);
  CHECK(runCairn("validate").exitCode == 2);
  TempShape s("M\n");
  CHECK(runCairn("validate --algorithm 3 " + s.path).exitCode == 2);
  CHECK(runCairn("validate --robot-width -1 " + s.path).exitCode == 2);
  CHECK(runCairn("validate --clearance grid --robot-width 0.75 " + s.path).exitCode == 2);
  const auto help = runCairn("--help");
  CHECK(help.exitCode == 0);
  CHECK_THAT(help.out, Catch::Contains("validate"));
}
