#pragma once
// Front and column measurements of a dam break, from fluid positions alone (no lists).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace sph {

// The robust front: sorts `xs` (the x of the fluid near the floor) and walks from the
// back, through gaps narrower than `gap`; returns the last x reached. A droplet or a
// splash that landed ahead of the tongue, beyond a gap wider than the kernel support,
// has no kernel contact with it and is not the front. NaN when `xs` is empty.
inline double joined_front(std::vector<double> xs, double gap) {
  if (xs.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(xs.begin(), xs.end());
  double front = xs.front();
  for (double x : xs) {
    if (x - front > gap) break;
    front = x;
  }
  return front;
}

}  // namespace sph
