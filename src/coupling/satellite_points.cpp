#include "fluidbed/coupling/satellite_points.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fluidbed {

namespace {

double radical_inverse(unsigned index, unsigned base) {
  double result = 0.0, fraction = 1.0 / base;
  while (index > 0) {
    result += fraction * (index % base);
    index /= base;
    fraction /= base;
  }
  return result;
}

bool inside(const Spherocylinder& s, const Vec3& x) {
  const double half = 0.5 * s.shaft_length_m;
  const double t = std::clamp(x.z(), -half, half);
  return (x - Vec3(0, 0, t)).squaredNorm() <= s.radius_m * s.radius_m;
}

// Reflects a coordinate into [0, length].
double mirror_into(double x, double length) {
  if (x < 0.0) x = -x;
  if (x > length) x = 2.0 * length - x;
  return std::clamp(x, 0.0, length);
}

int cell_index(double x, double inverse_h, int n) { return std::clamp(static_cast<int>(x * inverse_h), 0, n - 1); }

}  // namespace

std::vector<Vec3> satellite_offsets(const Spherocylinder& shape, int count) {
  if (count < 1) throw std::invalid_argument("satellite_offsets: need at least one point");
  std::vector<Vec3> points;
  points.reserve(static_cast<std::size_t>(count));
  if (count % 2 == 1) points.emplace_back(Vec3::Zero());
  const double R = shape.radius_m, reach = 0.5 * shape.shaft_length_m + R;
  for (unsigned index = 1; static_cast<int>(points.size()) < count; ++index) {
    const Vec3 x((2.0 * radical_inverse(index, 2) - 1.0) * R, (2.0 * radical_inverse(index, 3) - 1.0) * R,
                 (2.0 * radical_inverse(index, 5) - 1.0) * reach);
    if (!inside(shape, x)) continue;
    points.push_back(x);
    points.push_back(-x);
  }
  return points;
}

void ParticleCellWeights::compute(const ParticleState& p, const std::vector<Vec3>& body_offsets, const MacGrid& grid) {
  const std::size_t n = p.size();
  const std::size_t points = body_offsets.size();
  const double share = 1.0 / static_cast<double>(points);
  const double inv_h[3] = {1.0 / grid.dx_m, 1.0 / grid.dy_m, 1.0 / grid.dz_m};
  // At most one cell per point; a particle touches a few, so the scratch is a fixed-width table.
  scratch_cells_.resize(n * points);
  scratch_points_.resize(n * points);
  scratch_count_.resize(n);
#pragma omp parallel for schedule(static) if (n > kParallelMinParticles)
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t* cells = &scratch_cells_[i * points];
    int* counts = &scratch_points_[i * points];
    std::size_t unique = 0;
    const Eigen::Matrix3d rotation = p.orientation[i].toRotationMatrix();
    for (const Vec3& offset : body_offsets) {
      const Vec3 x = p.position[i] + rotation * offset;
      const int ci = cell_index(mirror_into(x.x(), grid.lx_m), inv_h[0], grid.nx);
      const int cj = cell_index(mirror_into(x.y(), grid.ly_m), inv_h[1], grid.ny);
      const int ck = cell_index(mirror_into(x.z(), grid.lz_m), inv_h[2], grid.nz);
      const std::size_t cell = grid.cell(ci, cj, ck);
      // Kept sorted by cell and merged: a short insertion, since the list holds a handful of cells.
      std::size_t k = 0;
      while (k < unique && cells[k] < cell) ++k;
      if (k < unique && cells[k] == cell) {
        ++counts[k];
        continue;
      }
      for (std::size_t m = unique; m > k; --m) {
        cells[m] = cells[m - 1];
        counts[m] = counts[m - 1];
      }
      cells[k] = cell;
      counts[k] = 1;
      ++unique;
    }
    scratch_count_[i] = unique;
  }
  offsets_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] = offsets_[i] + scratch_count_[i];
  cells_.resize(offsets_[n]);
  fractions_.resize(offsets_[n]);
#pragma omp parallel for schedule(static) if (n > kParallelMinParticles)
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < scratch_count_[i]; ++k) {
      cells_[offsets_[i] + k] = scratch_cells_[i * points + k];
      fractions_[offsets_[i] + k] = scratch_points_[i * points + k] * share;
    }
  }
}

std::vector<double> void_fraction_from_weights(const ParticleCellWeights& w, double particle_volume_m3,
                                               const MacGrid& grid) {
  std::vector<double> solid(grid.cell_count(), 0.0);
  // Serial, in particle order: the sums do not depend on the thread count.
  for (std::size_t k = 0; k < w.cells().size(); ++k) solid[w.cells()[k]] += w.fractions()[k] * particle_volume_m3;
  const double inv_cell = 1.0 / grid.cell_volume_m3();
  for (double& s : solid) s = 1.0 - s * inv_cell;
  return solid;
}

}  // namespace fluidbed
