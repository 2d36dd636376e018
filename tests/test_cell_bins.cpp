// Cell binning shared by the neighbour list, insertion and the overlap scan.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "fluidbed/core/cell_bins.hpp"
#include "fluidbed/dem/insertion.hpp"

namespace fluidbed {
namespace {

TEST(CellBins, CellsAreAtLeastTheMinimumEdge) {
  const CellBins bins = CellBins::with_min_edge(Vec3(0, 0, 0), Vec3(0.1, 0.1, 1.0), 0.0165);
  EXPECT_EQ(bins.cells(0), 6);  // 0.1 / 0.0165 = 6.06
  EXPECT_EQ(bins.cells(2), 60);
  // A box narrower than the edge is one cell.
  EXPECT_EQ(CellBins::with_min_edge(Vec3::Zero(), Vec3(0.01, 1, 1), 0.02).cells(0), 1);
}

TEST(CellBins, PointsOutsideOrNotFiniteGoToABoundaryCell) {
  const int cells[3] = {4, 5, 6};
  const CellBins bins(Vec3(-1, 0, 0), Vec3(2, 1, 1), cells);
  EXPECT_EQ(bins.coord(-1.5, 0), 0);
  EXPECT_EQ(bins.coord(1.5, 0), 3);
  EXPECT_EQ(bins.coord(std::numeric_limits<double>::quiet_NaN(), 1), 0);
  EXPECT_EQ(bins.coord(std::numeric_limits<double>::infinity(), 2), 5);
  EXPECT_EQ(bins.coord(0.0, 0), 2);  // -1 + 2 * 2/4
}

// Every pair of points closer than the edge is found among the neighbours of either point: the
// property every user of the bins relies on.
TEST(CellBins, CloserThanTheEdgeMeansFoundAround) {
  const double edge = 0.07;
  const CellBins bins = CellBins::with_min_edge(Vec3::Zero(), Vec3(1, 0.5, 0.3), edge);
  RandomStream rng(5);
  std::vector<Vec3> points(2000);
  for (auto& x : points) x = Vec3(rng.uniform(), 0.5 * rng.uniform(), 0.3 * rng.uniform());
  BinnedPoints binned;
  binned.sort(bins, points);
  ASSERT_EQ(binned.start.back(), 2000);
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::set<int> near;
    binned.for_each_near(bins, points[i], [&](int j) { near.insert(j); });
    for (std::size_t j = 0; j < points.size(); ++j) {
      if ((points[i] - points[j]).norm() < edge) EXPECT_TRUE(near.count(static_cast<int>(j))) << i << " " << j;
    }
  }
}

}  // namespace
}  // namespace fluidbed
