#pragma once
// Uniform cells over a box for neighbour searches (the Verlet-list build, random insertion, the
// overlap scan of input states): which cell a point is in, the 27 cells around it, and the points
// of every cell in one array (counting sort, so within a cell the points keep their order).
#include <algorithm>
#include <cstddef>
#include <vector>

#include "fluidbed/core/vec.hpp"

namespace fluidbed {

class CellBins {
 public:
  CellBins() = default;
  // cells_per_axis[a] >= 1 cells of equal size over [origin, origin + extent].
  CellBins(const Vec3& origin, const Vec3& extent, const int cells_per_axis[3]) : origin_(origin) {
    for (int a = 0; a < 3; ++a) {
      cells_[a] = std::max(1, cells_per_axis[a]);
      inverse_size_[a] = cells_[a] / extent[a];
    }
  }
  // As many cells as fit with an edge of at least min_edge (one if none fits), so that two points
  // closer than min_edge are in the same or adjacent cells.
  static CellBins with_min_edge(const Vec3& origin, const Vec3& extent, double min_edge) {
    int cells[3];
    for (int a = 0; a < 3; ++a) cells[a] = static_cast<int>(std::max(1.0, extent[a] / min_edge));
    return CellBins(origin, extent, cells);
  }

  int cells(int axis) const { return cells_[axis]; }
  std::size_t count() const { return static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2]; }
  // Points outside the box belong to the nearest boundary cell (particles poke out of the box by
  // an overlap); a NaN coordinate goes to cell 0, so a broken state cannot index out of range.
  int coord(double x, int axis) const {
    const double s = (x - origin_[axis]) * inverse_size_[axis];
    if (!(s > 0.0)) return 0;
    return s >= cells_[axis] ? cells_[axis] - 1 : static_cast<int>(s);
  }
  std::size_t index(int cx, int cy, int cz) const {
    return (static_cast<std::size_t>(cz) * cells_[1] + static_cast<std::size_t>(cy)) * cells_[0] + static_cast<std::size_t>(cx);
  }
  std::size_t cell_of(const Vec3& x) const { return index(coord(x.x(), 0), coord(x.y(), 1), coord(x.z(), 2)); }
  // f(cell index) for the cells around x's cell (itself included) that lie inside the grid, in
  // the order z, y, x outermost to innermost.
  template <class F>
  void for_each_cell_around(const Vec3& x, F&& f) const {
    const int c[3] = {coord(x.x(), 0), coord(x.y(), 1), coord(x.z(), 2)};
    for (int cz = std::max(0, c[2] - 1); cz <= std::min(cells_[2] - 1, c[2] + 1); ++cz)
      for (int cy = std::max(0, c[1] - 1); cy <= std::min(cells_[1] - 1, c[1] + 1); ++cy)
        for (int cx = std::max(0, c[0] - 1); cx <= std::min(cells_[0] - 1, c[0] + 1); ++cx) f(index(cx, cy, cz));
  }

 private:
  Vec3 origin_ = Vec3::Zero();
  int cells_[3] = {1, 1, 1};
  Vec3 inverse_size_ = Vec3::Ones();
};

// The points of every cell: points [start[c], start[c+1]) of `order` are those in cell c, in
// ascending point index. Buffers are reused by the next sort.
struct BinnedPoints {
  std::vector<int> start, order, cell_of_point;

  void sort(const CellBins& bins, const std::vector<Vec3>& points) {
    const std::size_t n = points.size();
    cell_of_point.resize(n);
    start.assign(bins.count() + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      cell_of_point[i] = static_cast<int>(bins.cell_of(points[i]));
      ++start[cell_of_point[i] + 1];
    }
    for (std::size_t c = 0; c < bins.count(); ++c) start[c + 1] += start[c];
    order.resize(n);
    fill_.assign(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill_[cell_of_point[i]]++] = static_cast<int>(i);
  }
  // f(j) for every point j in the cells around x.
  template <class F>
  void for_each_near(const CellBins& bins, const Vec3& x, F&& f) const {
    bins.for_each_cell_around(x, [&](std::size_t c) {
      for (int k = start[c]; k < start[c + 1]; ++k) f(order[k]);
    });
  }

 private:
  std::vector<int> fill_;
};

}  // namespace fluidbed
