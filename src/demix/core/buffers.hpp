#pragma once
// Buffers reused from step to step: grow with headroom so that the small fluctuations of list
// and ghost counts do not reallocate in steady state.
#include <cstddef>

namespace demix {

template <class Vector>
void reserve_with_headroom(Vector& v, std::size_t n) {
  if (v.capacity() < n) v.reserve(n + n / 4 + 16);
}

/// Bytes a vector holds (its capacity, not its size): the engine's memory report.
template <class Vector>
std::size_t held(const Vector& v) {
  return v.capacity() * sizeof(typename Vector::value_type);
}

}  // namespace demix
