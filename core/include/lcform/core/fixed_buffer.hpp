// The step's fixed buffers (the step allocates nothing: storage is sized
// before the run by a capacity that the code filling it declares, next to
// that code). Every write into one is checked where assertions are on -- the
// sanitizer tree (CMAKE_BUILD_TYPE=None) and Debug builds: a capacity that
// its filler outgrows aborts there, naming the expression, instead of
// writing past the end (or, for a reserved vector, reallocating inside the
// step). Release defines NDEBUG: the checks cost nothing there.
#pragma once

#include <cassert>
#include <cstddef>
#include <utility>

/// Aborts (with assertions on) where `buffer[index]` would lie outside the buffer.
#define LCFORM_ASSERT_FITS(index, buffer)                       \
  assert(static_cast<std::size_t>(index) < (buffer).size() && \
         "a fixed buffer of the step is smaller than what fills it")

namespace lcform {

/// Whether a vector reserved before the run has room for one more element
/// without reallocating; asserts that it has (with assertions on): the
/// guard of a push whose capacity was sized for every case.
template <class Vector>
bool has_reserved_room(const Vector& buffer) {
  const bool room = buffer.size() < buffer.capacity();
  assert(room && "a buffer reserved before the run is smaller than what fills it");
  return room;
}

/// push_back where the reserved capacity has room by construction (checked
/// with assertions on: has_reserved_room), so the step never reallocates.
template <class Vector, class Value>
void push_reserved(Vector& buffer, Value&& value) {
  has_reserved_room(buffer);
  buffer.push_back(std::forward<Value>(value));
}

}  // namespace lcform
