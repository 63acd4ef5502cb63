#pragma once
// Overloaded{f, g, ...}: one callable of several lambdas, for std::visit over a variant; a
// variant alternative without its lambda does not compile.

namespace apogee {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace apogee
