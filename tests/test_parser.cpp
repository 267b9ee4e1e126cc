// The .shape reader and writer (SPEC §1): what is accepted, where each error points, round trips.

#include <catch2/catch.hpp>
#include <random>
#include <string>

using namespace std::string_literals;

#include "geometry/InputError.h"
#include "geometry/ShapeParser.h"
#include "geometry/ShapeWriter.h"

using cairn::InputError;
using namespace cairn::geometry;

namespace {

// Parses `text` expecting an InputError at line:column whose message contains `fragment`.
void requireError(const std::string& text, int line, int column, const std::string& fragment) {
  try {
    parseShape(text, "t.shape");
    FAIL("no error for:\n" << text);
  } catch (const InputError& e) {
    INFO("message: " << e.what());
    CHECK(e.file() == "t.shape");
    CHECK(e.line() == line);
    CHECK(e.column() == column);
    CHECK_THAT(e.message(), Catch::Contains(fragment));
  }
}

std::vector<Cell> cellsOf(const std::string& text) { return parseShape(text, "t").cells(); }

}  // namespace

TEST_CASE("cells are marker-relative with y growing north") {
  const ShapeMap s = parseShape("##.\n.M#\n", "t");
  CHECK(s.size() == 4);
  CHECK(s.cells() == std::vector<Cell>{{0, 0}, {1, 0}, {-1, 1}, {0, 1}});
  CHECK(s.contains({0, 0}));
  CHECK(s.contains({-1, 1}));
  CHECK_FALSE(s.contains({1, 1}));
  CHECK(s.indexOf({1, 0}) == 1);
  CHECK(s.indexOf({5, 5}) == -1);
  CHECK(s.bounds().minX == -1);
  CHECK(s.bounds().maxY == 1);
}

TEST_CASE("header keys are read and defaults apply") {
  const ShapeMap s = parseShape(
      "; a comment\n\nname = tee-with-notch            ; optional, free text\n"
      "marker-edge = west\nrobot-width = 1.25\n####.\n#M###\n..#..\n",
      "t");
  CHECK(s.name() == "tee-with-notch");
  CHECK(s.markerEdge() == Direction::West);
  CHECK(s.robotWidth() == 1.25);
  CHECK(s.size() == 10);
  const ShapeMap d = parseShape("M\n", "t");
  CHECK(d.name().empty());
  CHECK_FALSE(d.markerEdge().has_value());
  CHECK(d.robotWidth() == 1.0);
}

TEST_CASE("line endings: CRLF and a missing final newline are accepted") {
  const auto lf = cellsOf("name = x\n##\nM#\n");
  CHECK(cellsOf("name = x\r\n##\r\nM#\r\n") == lf);
  CHECK(cellsOf("name = x\n##\nM#") == lf);
  CHECK(cellsOf("name = x\r\n##\r\nM#") == lf);
}

TEST_CASE("lines of different lengths: missing characters are empty") {
  CHECK(cellsOf("###\nM\n#.#\n") == cellsOf("###\nM..\n#.#\n"));
}

TEST_CASE("comments and trailing blank lines may follow the grid") {
  CHECK(cellsOf("M#\n; the end\n\n\n").size() == 2);
}

TEST_CASE("malformed input names line, column and what was expected") {
  SECTION("empty file") { requireError("", 1, 1, "empty file"); }
  SECTION("only a header") { requireError("name = x\n", 1, 1, "without a grid"); }
  SECTION("only comments") { requireError("; nothing\n; here\n", 2, 1, "without a grid"); }
  SECTION("no marker") { requireError("name = x\n###\n###\n", 2, 1, "no marker"); }
  SECTION("two markers") {
    requireError("#M#\n#.M\n", 2, 3, "a second marker 'M'; the first is at line 1, column 2");
  }
  SECTION("unknown character in the grid") {
    requireError("#M#\n#x#\n", 2, 2, "unexpected 'x' in the grid; expected '#'");
  }
  SECTION("unknown character before the grid") {
    requireError("hello\n#M\n", 1, 1, "expected a header line `key = value` or a grid line");
  }
  SECTION("a tab") { requireError("#M\t#\n", 1, 3, "unexpected tab"); }
  SECTION("trailing whitespace") { requireError("#M  \n", 1, 3, "trailing whitespace"); }
  SECTION("unknown header key") {
    requireError("colour = red\nM\n", 1, 1,
                 "unknown header key 'colour'; expected one of name, marker-edge, robot-width");
  }
  SECTION("header key indented") { requireError("  speed = 3\nM\n", 1, 3, "unknown header key 'speed'"); }
  SECTION("robot-width not a number") {
    requireError("robot-width = abc\nM\n", 1, 15, "expected a positive number");
  }
  SECTION("robot-width zero, negative, inf, nan, hex") {
    for (const char* v : {"0", "-1", "inf", "nan", "0x10", "1e", "1.5.2", ".", "1 2"}) {
      INFO(v);
      requireError(std::string("robot-width = ") + v + "\nM\n", 1, 15, "expected a positive number");
    }
  }
  SECTION("robot-width too large") { requireError("robot-width = 1e7\nM\n", 1, 15, "exceeds the limit"); }
  SECTION("marker-edge not a direction") {
    requireError("marker-edge = up\nM\n", 1, 15, "expected north, south, east or west");
  }
  SECTION("duplicate key") { requireError("name = a\nname = b\nM\n", 2, 1, "given twice"); }
  SECTION("empty key") { requireError(" = b\nM\n", 1, 2, "expected a header key"); }
  SECTION("header after the grid") {
    requireError("M#\nname = late\n", 2, 6, "header line after the grid");
  }
  SECTION("blank line inside the grid") {
    requireError("M#\n\n##\n", 2, 1, "blank line inside the grid");
  }
  SECTION("a non-UTF-8 byte, column counted in characters") {
    requireError("name = caf\xc3\xa9 \xff\nM\n", 1, 13, "byte 0xFF is not valid UTF-8");
  }
  SECTION("overlong UTF-8 and surrogates are not UTF-8") {
    requireError("name = \xc0\xaf\nM\n", 1, 8, "not valid UTF-8");
    requireError("name = \xed\xa0\x80\nM\n", 1, 8, "not valid UTF-8");
  }
  SECTION("UTF-8 in the grid is an unknown character at its character column") {
    requireError("; \xc3\xa9\n#\xc3\xa9M\n", 2, 2, "unexpected '\xc3\xa9'");
  }
  SECTION("a bare carriage return") { requireError("M\r#\n", 1, 2, "carriage return"); }
  SECTION("a NUL byte") { requireError("M\0#\n"s, 1, 2, "control character U+0000"); }
}

TEST_CASE("the grid size limit is a clear error, not an allocation") {
  std::string wide(kMaxGridColumns + 1, '#');
  wide[0] = 'M';
  requireError(wide + "\n", 1, kMaxGridColumns + 1, "limit of 5000 columns");
}

TEST_CASE("writeShape round-trips") {
  SECTION("hand-made designs with headers") {
    for (const char* text : {"M\n", "name = t\nmarker-edge = south\nrobot-width = 0.75\n##\nM#\n",
                             "#.#\n#M#\n", "#\n.\n.\nM\n", "..#\n.M#\n##\n",
                             // a name starting with ';' (no space before it: not a comment)
                             "name =;  a\nM\n", "name =;\nM#\n"}) {
      const ShapeMap a = parseShape(text, "t");
      const ShapeMap b = parseShape(writeShape(a), "t");
      INFO(text << "---\n" << writeShape(a));
      CHECK(a == b);
    }
  }
  SECTION("random designs, including empty rows and columns") {
    std::mt19937 rng(7);
    for (int n = 0; n < 200; ++n) {
      std::vector<Cell> cells{{0, 0}};
      std::uniform_int_distribution<int> coord(-6, 6);
      for (int k = 0; k < 15; ++k) cells.push_back({coord(rng), coord(rng)});
      const ShapeMap a(cells, {});
      const ShapeMap b = parseShape(writeShape(a), "t");
      REQUIRE(a == b);
    }
  }
}

TEST_CASE("readShapeFile refuses what is not a shape file") {
  auto requireFileError = [](const std::string& path, const std::string& fragment) {
    try {
      readShapeFile(path);
      FAIL("no error for " << path);
    } catch (const InputError& e) {
      CHECK(e.file() == path);
      CHECK(e.line() == 0);
      CHECK_THAT(e.message(), Catch::Contains(fragment));
    }
  };
  requireFileError("/nonexistent/x.shape", "no such file");
  requireFileError("/tmp", "is a directory");
}
