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

int cell_index(double x, double h, int n) { return std::clamp(static_cast<int>(x / h), 0, n - 1); }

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
  const double share = 1.0 / static_cast<double>(body_offsets.size());
  scratch_.resize(n);
#pragma omp parallel for schedule(static) if (n > kParallelMinParticles)
  for (std::size_t i = 0; i < n; ++i) {
    auto& mine = scratch_[i];
    mine.clear();
    const Eigen::Matrix3d rotation = p.orientation[i].toRotationMatrix();
    for (const Vec3& offset : body_offsets) {
      const Vec3 x = p.position[i] + rotation * offset;
      const int ci = cell_index(mirror_into(x.x(), grid.lx_m), grid.dx_m, grid.nx);
      const int cj = cell_index(mirror_into(x.y(), grid.ly_m), grid.dy_m, grid.ny);
      const int ck = cell_index(mirror_into(x.z(), grid.lz_m), grid.dz_m, grid.nz);
      mine.emplace_back(grid.cell(ci, cj, ck), 1);
    }
    // Merge points that fall in the same cell: a particle touches a few cells, not n_sp.
    std::sort(mine.begin(), mine.end());
    std::size_t out = 0;
    for (std::size_t k = 0; k < mine.size(); ++k) {
      if (out > 0 && mine[out - 1].first == mine[k].first) {
        ++mine[out - 1].second;
      } else {
        mine[out++] = mine[k];
      }
    }
    mine.resize(out);
  }
  offsets_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] = offsets_[i] + scratch_[i].size();
  cells_.resize(offsets_[n]);
  fractions_.resize(offsets_[n]);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t k = offsets_[i];
    for (const auto& [cell, points] : scratch_[i]) {
      cells_[k] = cell;
      fractions_[k] = points * share;
      ++k;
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
