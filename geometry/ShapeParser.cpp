#include "geometry/ShapeParser.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include "geometry/InputError.h"

namespace cairn::geometry {
namespace {

struct Line {
  int number = 0;         // 1-based
  std::string_view text;  // without the line ending
};

bool isBlank(std::string_view s) {
  return s.find_first_not_of(" \t") == std::string_view::npos;
}

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// 1-based character column of byte offset `byte` in a line already known to be valid UTF-8.
int columnOf(std::string_view line, std::size_t byte) {
  int col = 1;
  for (std::size_t i = 0; i < byte && i < line.size(); ++i)
    if ((static_cast<unsigned char>(line[i]) & 0xC0) != 0x80) ++col;
  return col;
}

// Length of the UTF-8 sequence starting at s[i], or 0 when it is not well-formed
// (overlong forms, surrogates and code points past U+10FFFF included).
std::size_t utf8Length(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  std::size_t n;
  std::uint32_t cp;
  if ((c & 0xE0) == 0xC0) n = 2, cp = c & 0x1F;
  else if ((c & 0xF0) == 0xE0) n = 3, cp = c & 0x0F;
  else if ((c & 0xF8) == 0xF0) n = 4, cp = c & 0x07;
  else return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (b(i + k) & 0x3F);
  }
  static constexpr std::uint32_t kMin[] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < kMin[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return n;
}

std::string describeChar(std::string_view line, std::size_t byte) {
  const unsigned char c = static_cast<unsigned char>(line[byte]);
  if (c == '\t') return "tab";
  if (c == ' ') return "space";
  if (c < 0x20 || c == 0x7F) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "U+%04X", c);
    return std::string("control character ") + buf;
  }
  const std::size_t n = utf8Length(line, byte);
  return "'" + std::string(line.substr(byte, n ? n : 1)) + "'";
}

class Parser {
 public:
  Parser(std::string_view text, const std::string& file) : text_(text), file_(file) {}

  ShapeMap run() {
    splitLines();
    if (text_.empty()) fail(1, 1, "empty file: expected optional header lines and a grid with one 'M'");
    // Editors add it unseen, and it would otherwise surface as an unknown key or character.
    if (text_.substr(0, 3) == "\xEF\xBB\xBF")
      fail(1, 1,
           "the file starts with a UTF-8 byte order mark (bytes EF BB BF, invisible in most "
           "editors); save it as UTF-8 without BOM");
    for (const Line& line : lines_) consume(line);
    return finish();
  }

 private:
  [[noreturn]] void fail(int line, int column, const std::string& msg) const {
    throw InputError(file_, line, column, msg);
  }

  // Splits on '\n', accepting "\r\n"; rejects malformed UTF-8 and bare '\r' with their position.
  void splitLines() {
    std::size_t start = 0;
    int number = 1;
    while (start <= text_.size()) {
      std::size_t end = text_.find('\n', start);
      const bool last = end == std::string_view::npos;
      if (last) end = text_.size();
      std::string_view t = text_.substr(start, end - start);
      if (!last && !t.empty() && t.back() == '\r') t.remove_suffix(1);
      for (std::size_t i = 0; i < t.size();) {
        const std::size_t n = utf8Length(t, i);
        if (n == 0) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "0x%02X", static_cast<unsigned char>(t[i]));
          fail(number, columnOf(t, i),
               std::string("byte ") + buf + " is not valid UTF-8; shape files are UTF-8 or ASCII text");
        }
        if (t[i] == '\r')
          fail(number, columnOf(t, i),
               "carriage return not followed by a line feed; lines end with LF or CRLF");
        i += n;
      }
      if (!(last && t.empty() && number > 1)) lines_.push_back({number, t});
      if (last) break;
      start = end + 1;
      ++number;
    }
  }

  void consume(const Line& line) {
    const std::string_view t = line.text;
    if (!isBlank(t) && trim(t).front() == ';') return;  // comment line
    if (isBlank(t)) {
      if (gridStart_ && !blankAfterGrid_) blankAfterGrid_ = line.number;
      return;
    }
    if (!gridStart_ && t.find('=') != std::string_view::npos) return header(line);
    if (gridStart_ && t.find('=') != std::string_view::npos)
      fail(line.number, columnOf(t, t.find('=')),
           "header line after the grid (which starts at line " + std::to_string(gridStart_) +
               "); header lines `key = value` must come before the grid");
    gridLine(line);
  }

  void header(const Line& line) {
    const std::string_view t = line.text;
    const std::size_t eq = t.find('=');
    const std::string_view rawKey = t.substr(0, eq);
    const std::string_view key = trim(rawKey);
    const std::size_t keyByte = rawKey.find_first_not_of(" \t");
    if (key.empty()) fail(line.number, columnOf(t, eq), "expected a header key before '='");
    std::string_view rest = t.substr(eq + 1);
    // A trailing comment is whitespace followed by ';' (SPEC's own example uses one).
    for (std::size_t i = 1; i < rest.size(); ++i)
      if (rest[i] == ';' && (rest[i - 1] == ' ' || rest[i - 1] == '\t')) {
        rest = rest.substr(0, i);
        break;
      }
    const std::string_view value = trim(rest);
    const std::size_t valueByte =
        value.empty() ? t.size() : eq + 1 + rest.find_first_not_of(" \t");
    const int keyCol = columnOf(t, keyByte), valueCol = columnOf(t, valueByte);
    auto seen = [&](bool& flag) {
      if (flag) fail(line.number, keyCol, "header key '" + std::string(key) + "' given twice");
      flag = true;
    };

    if (key == "name") {
      seen(seenName_);
      // The name reaches SVG, HTML, DOT and JSON output; control characters (ESC, BEL, DEL…)
      // are invalid in XML and can drive a terminal, so they are refused here, once, rather
      // than escaped differently by each writer.
      for (std::size_t i = 0; i < value.size(); ++i) {
        const unsigned char c = static_cast<unsigned char>(value[i]);
        // C1 controls (U+0080..U+009F) are 0xC2 0x80..0x9F in UTF-8.
        const bool c1 = c == 0xC2 && i + 1 < value.size() &&
                        (static_cast<unsigned char>(value[i + 1]) & 0xE0) == 0x80;
        if ((c < 0x20 && c != '\t') || c == 0x7F || c1) {
          char buf[16];
          if (c1)
            std::snprintf(buf, sizeof buf, "U+%04X", static_cast<unsigned char>(value[i + 1]));
          else
            std::snprintf(buf, sizeof buf, "0x%02X", c);
          fail(line.number, columnOf(t, valueByte + i),
               std::string("control character ") + buf +
                   " in the name; a name is printable text on one line");
        }
      }
      header_.name = std::string(value);
    } else if (key == "marker-edge") {
      seen(seenEdge_);
      const auto d = parseDirection(value);
      if (!d)
        fail(line.number, valueCol,
             "expected north, south, east or west for marker-edge, got '" + std::string(value) + "'");
      header_.markerEdge = d;
    } else if (key == "robot-width") {
      seen(seenWidth_);
      header_.robotWidth = positiveNumber(value, line.number, valueCol);
    } else {
      fail(line.number, keyCol,
           "unknown header key '" + std::string(key) +
               "'; expected one of name, marker-edge, robot-width");
    }
  }

  double positiveNumber(std::string_view v, int line, int col) const {
    const std::string s(v);
    const auto bad = [&] {
      fail(line, col,
           "expected a positive number of block widths for robot-width (such as 1 or 1.5), got '" +
               s + "'");
    };
    // Plain decimal notation only: strtod alone would also take "inf", "nan" and hex floats.
    std::size_t i = 0, digits = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
    if (i < s.size() && s[i] == '.') {
      ++i;
      while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
    }
    if (digits == 0) bad();
    if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
      ++i;
      if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
      std::size_t exp = 0;
      while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++exp;
      if (exp == 0) bad();
    }
    if (i != s.size()) bad();
    errno = 0;
    const double d = std::strtod(s.c_str(), nullptr);
    if (errno == ERANGE || !(d > 0)) bad();
    if (d > kMaxRobotWidth)
      fail(line, col, "robot-width " + s + " exceeds the limit of 1000000 block widths");
    return d;
  }

  void gridLine(const Line& line) {
    const std::string_view t = line.text;
    if (!gridStart_) gridStart_ = line.number;
    if (blankAfterGrid_)
      fail(blankAfterGrid_, 1,
           "blank line inside the grid (grid lines " + std::to_string(gridStart_) + " to " +
               std::to_string(line.number) + "); the grid's lines must be consecutive");
    for (std::size_t i = 0; i < t.size(); ++i) {
      const char c = t[i];
      if (c == '#' || c == '.' || c == 'M') continue;
      std::string what = describeChar(t, i);
      std::string hint;
      if (c == ' ' || c == '\t') {
        if (isBlank(t.substr(i))) hint = " (trailing whitespace is not allowed)";
      }
      const std::string expected =
          rows_.empty() ? "expected a header line `key = value` or a grid line of '#' (design cell), "
                          "'M' (marker) and '.' (empty)"
                        : "expected '#' (design cell), 'M' (marker) or '.' (empty)";
      fail(line.number, columnOf(t, i),
           "unexpected " + what + hint + (rows_.empty() ? "; " : " in the grid; ") + expected);
    }
    if (t.size() > static_cast<std::size_t>(kMaxGridColumns))
      fail(line.number, kMaxGridColumns + 1,
           "grid line longer than the limit of " + std::to_string(kMaxGridColumns) + " columns");
    const int row = static_cast<int>(rows_.size());
    if (row >= kMaxGridLines)
      fail(line.number, 1, "grid has more than the limit of " + std::to_string(kMaxGridLines) + " lines");
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] != 'M') continue;
      if (marker_)
        fail(line.number, static_cast<int>(i) + 1,
             "a second marker 'M'; the first is at line " + std::to_string(markerLine_) +
                 ", column " + std::to_string(markerCol_) + " and a design has exactly one");
      marker_ = Cell{static_cast<int>(i), -row};
      markerLine_ = line.number;
      markerCol_ = static_cast<int>(i) + 1;
    }
    rows_.push_back(t);
    lastGridLine_ = line.number;
  }

  ShapeMap finish() {
    if (!gridStart_) {
      const int after = lines_.empty() ? 1 : lines_.back().number;
      fail(after, 1,
           "reached the end of the file without a grid; expected lines of '#', 'M' and '.' "
           "with exactly one 'M'");
    }
    if (!marker_)
      fail(gridStart_, 1,
           "no marker: the grid (lines " + std::to_string(gridStart_) + " to " +
               std::to_string(lastGridLine_) + ") has no 'M'; exactly one design cell must be 'M'");
    std::vector<Cell> cells;
    for (std::size_t r = 0; r < rows_.size(); ++r)
      for (std::size_t i = 0; i < rows_[r].size(); ++i)
        if (rows_[r][i] != '.')
          cells.push_back(Cell{static_cast<int>(i), -static_cast<int>(r)} - *marker_);
    return ShapeMap(std::move(cells), header_);
  }

  std::string_view text_;
  const std::string& file_;
  std::vector<Line> lines_;
  ShapeMap::Header header_;
  bool seenName_ = false, seenEdge_ = false, seenWidth_ = false;
  int gridStart_ = 0, lastGridLine_ = 0, blankAfterGrid_ = 0;
  std::vector<std::string_view> rows_;
  std::optional<Cell> marker_;
  int markerLine_ = 0, markerCol_ = 0;
};

}  // namespace

ShapeMap parseShape(std::string_view text, const std::string& fileName) {
  return Parser(text, fileName).run();
}

ShapeMap readShapeFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(path, 0, 0, "cannot read: no such file");
  if (fs::is_directory(st)) throw InputError(path, 0, 0, "is a directory; expected a .shape file");
  if (!fs::is_regular_file(st)) throw InputError(path, 0, 0, "not a regular file; expected a .shape file");
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxShapeFileBytes)
    throw InputError(path, 0, 0,
                     "file of " + std::to_string(size) + " bytes exceeds the limit of 64 MiB");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, 0, "cannot read: permission denied or unreadable");
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  return parseShape(text, path);
}

std::vector<std::string> readShapeComments(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view t = trim(text.substr(start, end - start));
    if (!t.empty() && t.back() == '\r') t = trim(t.substr(0, t.size() - 1));
    if (!t.empty() && t.front() == ';') out.emplace_back(trim(t.substr(1)));
    start = end + 1;
  }
  return out;
}

}  // namespace cairn::geometry
