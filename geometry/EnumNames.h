#pragma once
// The names of an enum's values as one table, indexed by the value: toString and the matching
// parse read the same table, so a name is written once. For enums whose values run 0, 1, ... N-1.

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace cairn::geometry {

template <class E, std::size_t N>
class EnumNames {
 public:
  constexpr explicit EnumNames(std::array<std::string_view, N> names) : names_(names) {}

  // "?" for a value outside the table (a cast from a corrupt integer).
  constexpr std::string_view operator[](E e) const {
    const auto i = static_cast<std::size_t>(e);
    return i < N ? names_[i] : std::string_view("?");
  }
  constexpr std::optional<E> parse(std::string_view name) const {
    for (std::size_t i = 0; i < N; ++i)
      if (names_[i] == name) return static_cast<E>(i);
    return std::nullopt;
  }

 private:
  std::array<std::string_view, N> names_;
};

}  // namespace cairn::geometry
