// The overload set of lambdas for std::visit over the shape and motion
// variants (private to core/src).
#pragma once

namespace lcform::detail {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

}  // namespace lcform::detail
