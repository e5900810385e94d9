#pragma once
// Choose_Parent's search: the first collision-free candidate in order of cost.
#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

namespace carrt {

/// `order` = the positions of `cand` sorted by total, ties by position (the
/// order of a stable sort, without its heap buffer).
template <class C>
void sort_by_total(const std::vector<C>& cand, std::vector<std::size_t>& order) {
  order.resize(cand.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return cand[a].total < cand[b].total || (cand[a].total == cand[b].total && a < b);
  });
}

/// The index of the first candidate in (total, position) order that is free,
/// or cand.size() if none is. cand[i].valid is -1 (unknown: check(i) decides,
/// and the answer is stored), 0 (colliding) or 1 (free). The cheapest candidate
/// is almost always free, so minima are picked one at a time (O(n) each, strict
/// < keeping the lowest position among equal totals) and the candidates are
/// sorted into `order` only after `picks` of them collided. Either way check()
/// is called on the same candidates in the same order as in a walk of the
/// stable sort by total, so the answer and the collision checks are the same.
template <class C, class Check>
std::size_t first_free_by_total(std::vector<C>& cand, std::vector<std::size_t>& order, int picks,
                                Check&& check) {
  const std::size_t n = cand.size();
  for (int pick = 0; pick < picks; ++pick) {
    std::size_t best = n;
    double best_total = 0;  // in a register, as in cheapest_by_bound
    for (std::size_t i = 0; i < n; ++i)
      if (cand[i].valid != 0 && (best == n || cand[i].total < best_total)) {
        best = i;
        best_total = cand[i].total;
      }
    if (best == n) return n;
    if (cand[best].valid < 0) cand[best].valid = check(best) ? 1 : 0;
    if (cand[best].valid) return best;
  }
  sort_by_total(cand, order);
  for (const std::size_t i : order) {
    if (cand[i].valid < 0) cand[i].valid = check(i) ? 1 : 0;
    if (cand[i].valid) return i;
  }
  return n;
}

/// Choose_Parent under a lower bound (direction-dependent costs): cand[i].total
/// is a lower bound of the cost through candidate i, and exact(i) its exact
/// cost. The candidates are visited in (total, position) order until the next
/// bound cannot beat the best collision-free exact cost found; a visit calls
/// exact(i) and, when that beats the best, check(i) unless cand[i].valid is
/// known (the answer is stored). Returns the index of the cheapest free
/// candidate (the lowest position among equal exact costs), its total set to
/// its exact cost, or cand.size() if none is.
/// With `order_ready`, `order` already holds the sorted order. Otherwise a
/// tight bound ends the walk after a few visits, so minima are picked one at a
/// time (O(n) each) and the candidates are sorted into `order` only after
/// `picks` visits; the visits are those of a walk of the sorted order either
/// way. `order` holds the whole sorted order on return only if it was sorted
/// (its size is then cand.size()); otherwise it is empty.
///
/// With kPartition, the walk after the picks sorts only the candidates still
/// ahead of the last visit whose bound beats the best exact cost found so far
/// (the others cannot be visited: the best only falls), so `order` is never the
/// whole order; the visits are the same.
template <bool kPartition = false, class C, class Exact, class Check>
std::size_t cheapest_by_bound(std::vector<C>& cand, std::vector<std::size_t>& order,
                              bool order_ready, int picks, Exact&& exact, Check&& check) {
  const std::size_t n = cand.size();
  std::size_t best = n;
  double best_total = std::numeric_limits<double>::infinity();
  // Equal exact costs go to the lowest position, as in first_free_by_total, so
  // the answer does not depend on the bounds (collinear points tie exactly: a
  // fragment's straight run costs the same in one edge or two).
  const auto beats = [&](double total, std::size_t i) {
    return total < best_total || (total == best_total && best < n && i < best);
  };
  // False once the walk is over: no later candidate's bound beats best_total.
  const auto visit = [&](std::size_t i) {
    C& cd = cand[i];
    if (!beats(cd.total, i)) return false;
    const double total = exact(i);
    if (!beats(total, i)) return true;
    if (cd.valid < 0) cd.valid = check(i) ? 1 : 0;
    if (cd.valid) {
      best = i;
      best_total = total;
    }
    return true;
  };
  const auto finish = [&] {
    if (best < n) cand[best].total = best_total;
    return best;
  };
  if (order_ready) {
    for (const std::size_t i : order)
      if (!visit(i)) break;
    return finish();
  }
  order.clear();
  // The next candidate in (total, position) order after the one visited last.
  std::size_t last = n;
  for (int pick = 0; pick < picks; ++pick) {
    // The totals compared against stay in registers: reloading cand[next].total
    // chained each step's compare to the previous step's load (perf).
    const double last_total = last < n ? cand[last].total : 0.0;
    std::size_t next = n;
    double next_total = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const double t = cand[i].total;
      if (last < n && !(t > last_total || (t == last_total && i > last))) continue;
      if (next == n || t < next_total) {
        next = i;
        next_total = t;
      }
    }
    if (next == n || !visit(next)) return finish();
    last = next;
  }
  if constexpr (kPartition) {
    for (std::size_t i = 0; i < n; ++i)
      if (beats(cand[i].total, i) && (last == n || cand[i].total > cand[last].total ||
                                      (cand[i].total == cand[last].total && i > last)))
        order.push_back(i);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return cand[a].total < cand[b].total || (cand[a].total == cand[b].total && a < b);
    });
    for (const std::size_t i : order)
      if (!visit(i)) break;
    order.clear();
    return finish();
  }
  sort_by_total(cand, order);  // its first `picks` entries are the candidates visited
  for (std::size_t k = static_cast<std::size_t>(picks); k < n; ++k)
    if (!visit(order[k])) break;
  return finish();
}

}  // namespace carrt
