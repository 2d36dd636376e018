#include "fluidbed/dem/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "fluidbed/dem/segment_distance.hpp"

namespace fluidbed {

void NeighborList::build(const ParticleState& p, const std::vector<Vec3>& axes, const Spherocylinder& shape,
                         const Vec3& box_m, double skin_m) {
  const std::size_t n = p.size();
  const double half = 0.5 * shape.shaft_length_m;
  const double list_range = 2.0 * shape.radius_m + skin_m;
  // Two centres whose shafts are within list_range are at most L + list_range apart.
  const double cell_edge = shape.shaft_length_m + list_range;
  const CellBins bins = CellBins::with_min_edge(Vec3::Zero(), box_m, cell_edge);
  binned_.sort(bins, p.position);

  end_a_at_build_.resize(n);
  end_b_at_build_.resize(n);
  per_particle_.resize(n);
  const double range_sq = list_range * list_range;

#pragma omp parallel for schedule(dynamic, 64) if (n > kParallelMinParticles)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& xi = p.position[i];
    const Vec3& ui = axes[i];
    end_a_at_build_[i] = xi - half * ui;
    end_b_at_build_[i] = xi + half * ui;
    std::vector<int>& mine = per_particle_[i];
    mine.clear();
    binned_.for_each_near(bins, xi, [&](int j) {
      if (j <= static_cast<int>(i)) return;
      const Vec3& xj = p.position[j];
      if ((xj - xi).squaredNorm() > (cell_edge * cell_edge)) return;
      const auto cp = segment_closest_points(xi, ui, half, xj, axes[j], half);
      if (cp.distance_squared < range_sq) mine.push_back(j);
    });
    std::sort(mine.begin(), mine.end());
  }

  offsets_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] = offsets_[i] + per_particle_[i].size();
  partners_.resize(offsets_[n]);
  for (std::size_t i = 0; i < n; ++i) {
    std::copy(per_particle_[i].begin(), per_particle_[i].end(), partners_.begin() + offsets_[i]);
  }
  index_pair_rows();
  skin_m_ = skin_m;
  ++builds_;
}

void NeighborList::index_pair_rows() {
  pair_rows_.resize(partners_.size());
  for (std::size_t i = 0; i + 1 < offsets_.size(); ++i) {
    std::fill(pair_rows_.begin() + static_cast<std::ptrdiff_t>(offsets_[i]),
              pair_rows_.begin() + static_cast<std::ptrdiff_t>(offsets_[i + 1]), static_cast<int>(i));
  }
}

bool NeighborList::needs_rebuild(const ParticleState& p, const std::vector<Vec3>& axes,
                                 const Spherocylinder& shape) const {
  const std::size_t n = p.size();
  if (offsets_.size() != n + 1) return true;
  const double half = 0.5 * shape.shaft_length_m;
  const double limit_sq = 0.25 * skin_m_ * skin_m_;
  int moved = 0;
#pragma omp parallel for if (n > kParallelMinParticles) reduction(| : moved)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& u = axes[i];
    const Vec3 a = p.position[i] - half * u;
    const Vec3 b = p.position[i] + half * u;
    moved |= ((a - end_a_at_build_[i]).squaredNorm() > limit_sq ||
              (b - end_b_at_build_[i]).squaredNorm() > limit_sq);
  }
  return moved != 0;
}

void NeighborList::restore(std::vector<std::size_t> offsets, std::vector<int> partners, std::vector<Vec3> end_a,
                           std::vector<Vec3> end_b, double skin_m, std::size_t builds) {
  offsets_ = std::move(offsets);
  partners_ = std::move(partners);
  end_a_at_build_ = std::move(end_a);
  end_b_at_build_ = std::move(end_b);
  skin_m_ = skin_m;
  builds_ = builds;
  index_pair_rows();
}

}  // namespace fluidbed
