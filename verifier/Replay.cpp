#include "verifier/Replay.h"

#include <algorithm>
#include <stdexcept>

#include "verifier/DesignMasks.h"

namespace cairn::verifier {

using geometry::Cell;

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// Parses an optionally signed decimal integer at text[i], advancing i.
bool parseInt(std::string_view text, std::size_t& i, int& out) {
  std::size_t j = i;
  bool negative = false;
  if (j < text.size() && (text[j] == '-' || text[j] == '+')) negative = text[j++] == '-';
  const std::size_t digits = j;
  long long v = 0;
  while (j < text.size() && text[j] >= '0' && text[j] <= '9') {
    v = v * 10 + (text[j++] - '0');
    if (v > 1'000'000'000) return false;
  }
  if (j == digits) return false;
  out = static_cast<int>(negative ? -v : v);
  i = j;
  return true;
}

void skipSpaces(std::string_view text, std::size_t& i) {
  while (i < text.size() && isSpace(text[i])) ++i;
}

// One "x,y" at text[i] (spaces allowed around the numbers), advancing i.
bool parsePair(std::string_view text, std::size_t& i, Cell& out) {
  skipSpaces(text, i);
  if (!parseInt(text, i, out.x)) return false;
  skipSpaces(text, i);
  if (i >= text.size() || text[i] != ',') return false;
  ++i;
  skipSpaces(text, i);
  return parseInt(text, i, out.y);
}

}  // namespace

std::optional<Cell> parseCell(std::string_view text) {
  std::size_t i = 0;
  Cell c;
  if (!parsePair(text, i, c)) return std::nullopt;
  skipSpaces(text, i);
  if (i != text.size()) return std::nullopt;
  return c;
}

std::vector<Cell> parseTrace(std::string_view text) {
  // Brackets and parentheses only decorate ("(1, 0) (2, 0)", "[[1, 0], [2, 0]]"): read them as
  // spaces; pairs are separated by spaces or by one comma.
  std::string plain(text);
  for (char& c : plain)
    if (c == '(' || c == ')' || c == '[' || c == ']') c = ' ';
  const std::string_view t = plain;
  std::vector<Cell> out;
  std::size_t i = 0;
  for (;;) {
    skipSpaces(t, i);
    if (i >= t.size()) break;
    if (!out.empty() && t[i] == ',') {
      ++i;
      skipSpaces(t, i);
    }
    const std::string element = "trace element " + std::to_string(out.size() + 1);
    Cell c;
    if (!parsePair(t, i, c))
      throw std::invalid_argument(element + ": expected x,y (two integers) at character " +
                                  std::to_string(i + 1) + " of \"" + std::string(text) + "\"");
    if (i < t.size() && !isSpace(t[i]) && t[i] != ',')
      throw std::invalid_argument(element + ": unexpected '" + std::string(1, t[i]) +
                                  "' at character " + std::to_string(i + 1));
    out.push_back(c);
  }
  return out;
}

ReplayResult replay(const geometry::ShapeMap& design, const RuleSet& rules,
                    const std::vector<Cell>& trace) {
  const DesignMasks masks(design);
  const std::size_t words = masks.words();
  // Malformed traces are rejected before anything is replayed.
  std::vector<int> stepOf(design.size(), -1);
  stepOf[masks.markerIndex()] = 0;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const std::string step = "trace step " + std::to_string(i + 1) + ": ";
    const int idx = design.indexOf(trace[i]);
    if (idx < 0)
      throw std::invalid_argument(step + geometry::toString(trace[i]) +
                                  " is not a cell of the design");
    int& seen = stepOf[static_cast<std::size_t>(idx)];
    if (seen == 0)
      throw std::invalid_argument(step + geometry::toString(trace[i]) +
                                  " is the marker, which holds the first block already");
    if (seen > 0)
      throw std::invalid_argument(step + geometry::toString(trace[i]) +
                                  " appears already at step " + std::to_string(seen));
    seen = static_cast<int>(i + 1);
  }

  std::vector<Word> p(words, 0), attachable(words, 0);
  CellSetRef{p}.set(masks.markerIndex());
  std::vector<std::uint8_t> protocol(rules.protocolBytes()), nextProtocol(rules.protocolBytes());
  rules.initialProtocol(protocol);
  auto computeAttachable = [&] {
    std::fill(attachable.begin(), attachable.end(), 0);
    rules.attachable(CellSetView{p}, protocol, CellSetRef{attachable});
  };
  auto anyAttachable = [&] {
    return std::any_of(attachable.begin(), attachable.end(), [](Word w) { return w != 0; });
  };

  ReplayResult r;
  r.traceLength = trace.size();
  computeAttachable();
  for (const Cell c : trace) {
    const auto idx = static_cast<std::size_t>(design.indexOf(c));
    ReplayStep s;
    s.cell = c;
    s.allowed = CellSetView{attachable}.test(idx);
    if (!s.allowed) {
      s.reason = rules.refusal(CellSetView{p}, protocol, idx);
      r.refused = r.steps.size();
      r.steps.push_back(std::move(s));
      break;
    }
    nextProtocol = protocol;
    if (!protocol.empty()) rules.attach(CellSetView{p}, protocol, idx, nextProtocol);
    CellSetRef{p}.set(idx);
    protocol.swap(nextProtocol);
    computeAttachable();
    for (const Violation& v : violationsOf(design, masks, CellSetView{p}, anyAttachable()))
      s.violations.push_back(v.kind);
    r.steps.push_back(std::move(s));
  }
  r.structure = cellsOf(design, CellSetView{p});
  r.violations = violationsOf(design, masks, CellSetView{p}, anyAttachable());
  r.complete = r.structure.size() == design.size();
  return r;
}

}  // namespace cairn::verifier
