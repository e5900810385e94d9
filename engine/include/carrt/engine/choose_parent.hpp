#pragma once
// Choose_Parent's search: the first collision-free candidate in order of cost.
#include <algorithm>
#include <cstddef>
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
    for (std::size_t i = 0; i < n; ++i)
      if (cand[i].valid != 0 && (best == n || cand[i].total < cand[best].total)) best = i;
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

}  // namespace carrt
