#include "carrt/kernels/cell_lists.hpp"

#include <algorithm>
#include <cmath>

namespace carrt::kernels {

CellLists2::Bounds padded_disc_bounds(double cx, double cy, double r) {
  const double pad = r * (1.0 + 1e-9) + 1e-12 * (std::fabs(cx) + std::fabs(cy));
  return {cx - pad, cx + pad, cy - pad, cy + pad};
}

CellLists2::CellLists2(const std::vector<Bounds>& items, std::size_t from) {
  const std::size_t n = items.size();
  if (n < from || n == 0) return;
  lo_[0] = lo_[1] = INFINITY;
  hi_[0] = hi_[1] = -INFINITY;
  for (const Bounds& bb : items) {
    lo_[0] = std::min(lo_[0], bb[0]);
    hi_[0] = std::max(hi_[0], bb[1]);
    lo_[1] = std::min(lo_[1], bb[2]);
    hi_[1] = std::max(hi_[1], bb[3]);
  }
  const double wx = hi_[0] - lo_[0], wy = hi_[1] - lo_[1];
  const double side = std::sqrt(wx * wy / static_cast<double>(n));
  for (int k = 0; k < 2; ++k) {
    const double w = k == 0 ? wx : wy;
    const double cells = side > 0 ? std::ceil(w / side) : 1.0;
    n_[k] = static_cast<std::size_t>(std::clamp(cells, 1.0, 1024.0));
    h_[k] = w / static_cast<double>(n_[k]);
    inv_h_[k] = h_[k] > 0 ? 1.0 / h_[k] : 0.0;
  }
  std::vector<std::size_t> count(n_[0] * n_[1] + 1, 0);
  const auto each_cell = [&](const Bounds& bb, auto&& f) {
    for (std::size_t j = cell(1, bb[2]); j <= cell(1, bb[3]); ++j)
      for (std::size_t i = cell(0, bb[0]); i <= cell(0, bb[1]); ++i) f(j * n_[0] + i);
  };
  for (const Bounds& bb : items) each_cell(bb, [&](std::size_t c) { ++count[c + 1]; });
  for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
  if (count.back() > 32 * n + 4 * (count.size() - 1)) {
    n_[0] = n_[1] = 0;
    return;
  }
  first_.assign(count.begin(), count.end());
  ids_.resize(first_.back());
  for (std::size_t id = 0; id < n; ++id)
    each_cell(items[id], [&](std::size_t c) { ids_[count[c]++] = static_cast<std::uint32_t>(id); });
}

std::size_t CellLists2::cell(int axis, double v) const {
  const double g = std::floor((v - lo_[axis]) * inv_h_[axis]);
  if (!(g > 0)) return 0;
  return std::min(static_cast<std::size_t>(std::min(g, 1e9)), n_[axis] - 1);
}

}  // namespace carrt::kernels
