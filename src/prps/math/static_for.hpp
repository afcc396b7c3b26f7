#pragma once
// Loops whose bounds are compile-time constants, for the fixed-size kernels that must unroll
// completely (constant indices become addressing-mode offsets instead of loop counters).
#include <type_traits>
#include <utility>

namespace prps::math {

/// Calls f(std::integral_constant<int, I>{}) for I = Begin .. End - 1, in order: a fold over an
/// index sequence rather than recursion, one call level per loop (the compiler may still keep a
/// large loop body out of line; the indices inside it are constants either way).
template <int Begin, int End, class F>
[[gnu::always_inline]] inline void static_for(F&& f) {
  if constexpr (Begin < End) {
    [&]<int... I>(std::integer_sequence<int, I...>) __attribute__((always_inline)) {
      (f(std::integral_constant<int, Begin + I>{}), ...);
    }
    (std::make_integer_sequence<int, End - Begin>{});
  }
}

}  // namespace prps::math
