#pragma once
// Cell-linked neighbour search (SEED-SUMMARY 3.2.1). Cells have the side of the kernel
// support, so every neighbour of a particle lies in the 3^D cells around its own.
// The grid spans the fluid's current bounding box plus one cell (as SPHysics grows and
// shrinks its grid with the particles), so an empty part of the tank costs nothing.
// Particles are sorted by cell with a counting sort (histogram, prefix sum, scatter);
// cells are numbered x fastest, so the three cells of a row along x are contiguous in
// memory and a particle's neighbours come in 3^(D-1) contiguous index ranges.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/particles/particle_set.hpp"

namespace sph {

template <int D>
class CellGrid {
 public:
  static constexpr int kRows = D == 1 ? 1 : (D == 2 ? 3 : 9);
  struct Range {
    std::uint32_t begin, end;
  };
  using Ranges = std::array<Range, kRows>;

  // One particle set's place in the grid: particles [0, binned) are sorted by cell,
  // cell c holds [start[c], start[c + 1]); particles from `binned` on lie outside it.
  struct Index {
    std::vector<std::uint32_t> start;
    std::uint32_t binned = 0;
    std::vector<std::uint32_t> order;       // the last sort's order (new[i] = old[order[i]])
    std::vector<std::uint32_t> cell, fill;  // scratch kept between sorts: no allocation per step
  };

  // Covers the box [lo, hi] (expanded by one cell on each side) with cells of side `cell`.
  void cover(const Vec<D>& lo, const Vec<D>& hi, double cell) {
    cell_ = cell;
    inv_cell_ = 1.0 / cell;
    ncells_ = 1;
    for (int d = 0; d < D; ++d) {
      origin_[d] = lo[d] - cell;
      const double extent = (hi[d] + cell) - origin_[d];
      dims_[d] = std::max(1, static_cast<int>(std::floor(extent * inv_cell_)) + 1);
      ncells_ *= static_cast<std::size_t>(dims_[d]);
    }
  }

  // Cell coordinate along d, or -1 / dims when outside.
  int coord(double x, int d) const { return static_cast<int>(std::floor((x - origin_[d]) * inv_cell_)); }

  bool inside(const Vec<D>& x) const {
    for (int d = 0; d < D; ++d) {
      const int c = coord(x[d], d);
      if (c < 0 || c >= dims_[d]) return false;
    }
    return true;
  }

  std::size_t cell_of(const Vec<D>& x) const {
    std::size_t id = 0, stride = 1;
    for (int d = 0; d < D; ++d) {
      const int c = std::clamp(coord(x[d], d), 0, dims_[d] - 1);
      id += static_cast<std::size_t>(c) * stride;
      stride *= static_cast<std::size_t>(dims_[d]);
    }
    return id;
  }

  // Counting sort of `set` into the grid. Returns the order (new[i] = old[order[i]]),
  // binned particles first, sorted by cell and stable within a cell; fills `index`.
  std::vector<std::uint32_t> sort(const VecArray<D>& x, Index& index) const {
    const std::size_t n = x.size();
    std::vector<std::uint32_t> cell(n);
    const auto outside = static_cast<std::uint32_t>(ncells_);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) cell[i] = inside(x[i]) ? static_cast<std::uint32_t>(cell_of(x[i])) : outside;
    index.start.assign(ncells_ + 2, 0);
    for (std::size_t i = 0; i < n; ++i) ++index.start[cell[i] + 1];
    for (std::size_t c = 0; c <= ncells_; ++c) index.start[c + 1] += index.start[c];
    index.binned = index.start[ncells_];
    std::vector<std::uint32_t> fill(index.start.begin(), index.start.end() - 1);
    std::vector<std::uint32_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[fill[cell[i]]++] = static_cast<std::uint32_t>(i);
    index.start.resize(ncells_ + 1);
    return order;
  }

  // The contiguous index ranges of `index` that hold every particle within one cell
  // side of x (x must lie inside the grid). Empty ranges have begin == end.
  Ranges ranges(const Vec<D>& x, const Index& index) const {
    Ranges out{};
    int c[3] = {0, 0, 0};
    for (int d = 0; d < D; ++d) c[d] = std::clamp(coord(x[d], d), 0, dims_[d] - 1);
    const int x0 = std::max(c[0] - 1, 0), x1 = std::min(c[0] + 1, dims_[0] - 1);
    int k = 0;
    auto row = [&](std::size_t base) { out[k++] = Range{index.start[base + x0], index.start[base + x1 + 1]}; };
    if constexpr (D == 1) {
      row(0);
    } else if constexpr (D == 2) {
      for (int dz = -1; dz <= 1; ++dz) {
        const int z = c[1] + dz;
        if (z < 0 || z >= dims_[1])
          out[k++] = Range{0, 0};
        else
          row(static_cast<std::size_t>(z) * dims_[0]);
      }
    } else {
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy) {
          const int z = c[2] + dz, y = c[1] + dy;
          if (z < 0 || z >= dims_[2] || y < 0 || y >= dims_[1])
            out[k++] = Range{0, 0};
          else
            row((static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0]);
        }
    }
    return out;
  }

  double cell_size() const {
    return cell_;
  }
  std::size_t cell_count() const {
    return ncells_;
  }
  const std::array<int, 3>& dims() const {
    return dims_;
  }
  const std::array<double, 3>& origin() const {
    return origin_;
  }

 private:
  double cell_ = 1, inv_cell_ = 1;
  std::array<double, 3> origin_{0, 0, 0};
  std::array<int, 3> dims_{1, 1, 1};
  std::size_t ncells_ = 1;
};

}  // namespace sph
