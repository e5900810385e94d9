#pragma once
// A strong cost type and the compile-time cost-objective concept (after OMPL's
// base/Cost.h and OptimizationObjective, without the virtual calls).
#include <compare>
#include <concepts>
#include <limits>

namespace carrt {

/// An accumulated path cost. Additive: combine(a, b) = a + b; identity 0.
struct Cost {
  double value = 0.0;
  friend constexpr Cost operator+(Cost a, Cost b) { return {a.value + b.value}; }
  friend constexpr auto operator<=>(Cost a, Cost b) = default;
  static constexpr Cost infinite() { return {std::numeric_limits<double>::infinity()}; }
};

/// What a planner needs of a cost model over states S: the exact cost of the
/// straight motion a -> b, an admissible heuristic (a lower bound of that
/// cost), the monoid operations and the order. Edge costs must be >= 0.
template <class O, class S>
concept CostObjective = requires(const O& o, const S& a, const S& b, Cost c1, Cost c2) {
  { o.motion_cost(a, b) } -> std::same_as<Cost>;
  { o.heuristic(a, b) } -> std::same_as<Cost>;
  { O::identity() } -> std::same_as<Cost>;
  { O::combine(c1, c2) } -> std::same_as<Cost>;
  { O::better(c1, c2) } -> std::same_as<bool>;
  { O::kSymmetric } -> std::convertible_to<bool>;
};

/// Mixin for the additive objectives used throughout carrt.
struct AdditiveCost {
  static constexpr Cost identity() { return {0.0}; }
  static constexpr Cost combine(Cost a, Cost b) { return a + b; }
  static constexpr bool better(Cost a, Cost b) { return a.value < b.value; }
};

}  // namespace carrt
