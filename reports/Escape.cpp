#include "reports/Escape.h"

#include <cstdint>

namespace cairn::reports {
namespace {

constexpr std::string_view kReplacement = "\xEF\xBF\xBD";  // U+FFFD

// The length of the valid UTF-8 sequence at s[i] (overlong forms, surrogates and code points past
// U+10FFFF are invalid), 0 when there is none; *cp receives its code point.
std::size_t sequenceAt(std::string_view s, std::size_t i, std::uint32_t* cp) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const unsigned char c = b(0);
  std::size_t n;
  std::uint32_t v, min;
  if (c < 0x80) {
    *cp = c;
    return 1;
  } else if ((c & 0xE0) == 0xC0) {
    n = 2, v = c & 0x1F, min = 0x80;
  } else if ((c & 0xF0) == 0xE0) {
    n = 3, v = c & 0x0F, min = 0x800;
  } else if ((c & 0xF8) == 0xF0) {
    n = 4, v = c & 0x07, min = 0x10000;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(k) & 0xC0) != 0x80) return 0;
    v = (v << 6) | (b(k) & 0x3F);
  }
  if (v < min || v > 0x10FFFF || (v >= 0xD800 && v <= 0xDFFF)) return 0;
  *cp = v;
  return n;
}

// Calls emit(code point, bytes) for each valid sequence and bad() for each invalid byte.
template <class Emit, class Bad>
void forEachCodePoint(std::string_view s, Emit emit, Bad bad) {
  for (std::size_t i = 0; i < s.size();) {
    std::uint32_t cp = 0;
    const std::size_t n = sequenceAt(s, i, &cp);
    if (n == 0) {
      bad();
      ++i;
      continue;
    }
    emit(cp, s.substr(i, n));
    i += n;
  }
}

std::string markup(std::string_view s, bool html) {
  std::string out;
  out.reserve(s.size());
  forEachCodePoint(
      s,
      [&](std::uint32_t cp, std::string_view bytes) {
        switch (cp) {
          case '&': out += "&amp;"; return;
          case '<': out += "&lt;"; return;
          case '>': out += "&gt;"; return;
          case '"': out += "&quot;"; return;
          case '\'': out += "&#39;"; return;
          default: break;
        }
        const bool c0 = cp < 0x20 && cp != '\t' && cp != '\n' && cp != '\r';
        const bool c1 = html && (cp == 0x7F || (cp >= 0x80 && cp <= 0x9F));
        const bool nonChar = cp == 0xFFFE || cp == 0xFFFF;
        if (c0 || c1 || nonChar)
          out += kReplacement;
        else
          out += bytes;
      },
      [&] { out += kReplacement; });
  return out;
}

}  // namespace

std::string escapeXml(std::string_view s) { return markup(s, false); }

std::string escapeHtml(std::string_view s) { return markup(s, true); }

std::string escapeDot(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  forEachCodePoint(
      s,
      [&](std::uint32_t cp, std::string_view bytes) {
        if (cp == '"' || cp == '\\') {
          out += '\\';
          out += static_cast<char>(cp);
        } else if (cp == '\n') {
          out += "\\n";
        } else if (cp < 0x20 || cp == 0x7F) {
          out += kReplacement;
        } else {
          out += bytes;
        }
      },
      [&] { out += kReplacement; });
  return out;
}

std::string validUtf8(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  forEachCodePoint(
      s, [&](std::uint32_t, std::string_view bytes) { out += bytes; },
      [&] { out += kReplacement; });
  return out;
}

std::string shellWord(std::string_view w) {
  if (!w.empty() && w.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-./,+=:") == std::string_view::npos)
    return std::string(w);
  std::string q = "'";
  for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace cairn::reports
