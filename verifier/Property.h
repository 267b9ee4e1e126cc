#pragma once
// The three properties checked on every reachable partial structure (SPEC §3), named as JSON and
// text name them.

#include <array>
#include <cstdint>
#include <string_view>

namespace cairn::verifier {

enum class Property : std::uint8_t {
  DeadEnd,  // P != S and no site is attachable
  Blocked,  // a site of S \ P has blocks of P on two opposite sides
  Trapped,  // a site of S \ P cannot be reached from outside the bounding box through S \ P
};

inline constexpr std::array<Property, 3> kProperties = {Property::DeadEnd, Property::Blocked,
                                                        Property::Trapped};

// Bit of a property in a violation mask.
constexpr std::uint8_t bitOf(Property p) {
  return static_cast<std::uint8_t>(1u << static_cast<int>(p));
}

// "dead_end", "blocked", "trapped" (JSON `kind`, SPEC §4).
constexpr std::string_view toString(Property p) {
  switch (p) {
    case Property::DeadEnd:
      return "dead_end";
    case Property::Blocked:
      return "blocked";
    case Property::Trapped:
      return "trapped";
  }
  return "?";
}
// "dead end", "blocked site", "trapped site" (text reports).
constexpr std::string_view describe(Property p) {
  switch (p) {
    case Property::DeadEnd:
      return "dead end";
    case Property::Blocked:
      return "blocked site";
    case Property::Trapped:
      return "trapped site";
  }
  return "?";
}

// The property a counterexample names when its state violates several: the most specific cause
// first (a blocked or trapped site is why construction cannot finish; a dead end is often their
// consequence).
constexpr Property primaryViolation(std::uint8_t mask) {
  if (mask & bitOf(Property::Blocked)) return Property::Blocked;
  if (mask & bitOf(Property::Trapped)) return Property::Trapped;
  return Property::DeadEnd;
}

}  // namespace cairn::verifier
