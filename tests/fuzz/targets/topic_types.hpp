// The fuzz targets' numbering of the topic types: index i is the i-th type of
// tp::recorder::AllTypes (every topic type). fuzz_cdr takes the type from its first input byte
// (modulo the count); make_seeds writes one seed per type with that byte.
#pragma once

#include <cstddef>
#include <tuple>
#include <utility>

#include "recorder/codec.hpp"

namespace tp::fuzz {

inline constexpr std::size_t kTopicTypes = std::tuple_size_v<tp::recorder::AllTypes>;

namespace detail {
template <class F, std::size_t... I>
void with_type_at(std::size_t index, F& f, std::index_sequence<I...>) {
  ((index == I ? (f(static_cast<std::tuple_element_t<I, tp::recorder::AllTypes>*>(nullptr)), 0)
               : 0),
   ...);
}
}  // namespace detail

/// Calls `f(static_cast<T*>(nullptr))` for the topic type T numbered `index` (< kTopicTypes).
template <class F>
void with_type_at(std::size_t index, F&& f) {
  detail::with_type_at(index, f, std::make_index_sequence<kTopicTypes>{});
}

}  // namespace tp::fuzz
