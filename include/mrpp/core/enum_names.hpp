#pragma once
// An enum's names in one table, read both ways (to text and back), so each name is written once.

#include <cstddef>
#include <optional>
#include <string_view>

namespace mrpp {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

/// The name of `value` in `names`, or `unknown` if the table lacks it.
template <class E, std::size_t N>
constexpr std::string_view enum_name(const EnumName<E> (&names)[N], E value,
                                     std::string_view unknown) {
  for (const EnumName<E>& n : names) {
    if (n.value == value) return n.name;
  }
  return unknown;
}

/// The value named `text` in `names`, if any.
template <class E, std::size_t N>
constexpr std::optional<E> enum_from_name(const EnumName<E> (&names)[N], std::string_view text) {
  for (const EnumName<E>& n : names) {
    if (n.name == text) return n.value;
  }
  return std::nullopt;
}

}  // namespace mrpp
