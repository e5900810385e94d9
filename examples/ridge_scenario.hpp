#pragma once
// The examples' scenario, built in memory (no files): a 10 x 10 m costmap from a
// formula, two obstacles, start and goal.
#include <carrt/engine/api.hpp>
#include <cmath>
#include <cstddef>
#include <memory>

inline carrt::PlaneScenario ridge_scenario() {
  carrt::PlaneScenario s;
  s.name = "in-memory";
  s.lo[0] = s.lo[1] = 0.0;
  s.hi[0] = s.hi[1] = 10.0;
  s.start = {1.0, 1.0};
  s.goal_center = {9.0, 9.0};
  s.goal_radius = 0.5;
  s.obstacles.boxes.push_back({{4.0, 0.5}, {5.0, 4.5}});
  s.obstacles.circles.push_back({{3.0, 7.0}, 1.0});

  // Cost per metre: a ridge across the diagonal x + y = 10 with a cheap pass at (5, 5).
  auto map = std::make_shared<carrt::kernels::Grid2>();
  map->rows = map->cols = 101;
  map->xmin = map->ymin = 0.0;
  map->xmax = map->ymax = 10.0;
  map->values.resize(map->rows * map->cols);
  for (std::size_t i = 0; i < map->rows; ++i)
    for (std::size_t j = 0; j < map->cols; ++j) {
      const double x = 0.1 * static_cast<double>(j), y = 0.1 * static_cast<double>(i);
      const double ridge = std::exp(-0.5 * (x + y - 10.0) * (x + y - 10.0));
      const double pass = std::exp(-0.25 * (x - y) * (x - y));
      map->values[i * map->cols + j] = 0.1 + ridge * (1.0 - 0.9 * pass);
    }
  s.map = map;
  s.cost_type = carrt::CostType::Integral;
  s.epsilon = 0.01;
  return s;
}
