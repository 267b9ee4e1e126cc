#pragma once
// One escaping function per output language, for every string that comes from input (file paths,
// design names, messages quoting input). Each returns text that is well-formed in its language
// whatever bytes it is given: invalid UTF-8 and control characters that the language cannot carry
// become U+FFFD (or a visible escape), so no input can end an attribute, open an element or inject
// a Graphviz attribute. (Promela, written by the verifier, has its own in verifier/PromelaExport.cpp.)

#include <string>
#include <string_view>

namespace cairn::reports {

// XML 1.0 text and attribute values (SVG): & < > " ' as entities; characters XML forbids
// (C0 controls other than tab, LF and CR; invalid UTF-8) as U+FFFD.
std::string escapeXml(std::string_view s);

// HTML text and double- or single-quoted attribute values: as XML, and C1 controls and DEL as
// U+FFFD too, since HTML treats them as parse errors.
std::string escapeHtml(std::string_view s);

// The inside of a double-quoted Graphviz DOT string: \ and " escaped, a line break as \n,
// other control characters and invalid UTF-8 as U+FFFD.
std::string escapeDot(std::string_view s);

// Valid UTF-8 with every invalid byte as U+FFFD; JSON writers escape the rest themselves.
std::string validUtf8(std::string_view s);

// One word of a POSIX shell command line (the `cairn replay` hints, a report's reproduce lines):
// unchanged when it holds only characters of paths people type, single-quoted otherwise.
std::string shellWord(std::string_view w);

}  // namespace cairn::reports
