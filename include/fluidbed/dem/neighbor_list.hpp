#pragma once
// Broad search: a cell-linked list builds a Verlet list of candidate pairs, kept until some
// particle's shaft end points have moved more than half the skin (then no pair outside the list
// can have come into contact, because every shaft point moves no more than its end points).
#include <cstddef>
#include <vector>

#include "fluidbed/core/cell_bins.hpp"
#include "fluidbed/dem/particle_state.hpp"

namespace fluidbed {

class NeighborList {
 public:
  // A pair is listed when its shaft (segment) distance is below contact range + skin.
  // axes[i] is particle i's unit axis (precomputed once per step by the caller).
  void build(const ParticleState& p, const std::vector<Vec3>& axes, const Spherocylinder& shape, const Vec3& box_m,
             double skin_m);
  bool needs_rebuild(const ParticleState& p, const std::vector<Vec3>& axes, const Spherocylinder& shape) const;

  // Half list in CSR form: partners j > i of particle i are partners[begin(i) .. begin(i+1)),
  // sorted ascending, so history can be carried over to the next list by a merge.
  std::size_t begin(std::size_t i) const { return offsets_[i]; }
  std::size_t pair_count() const { return partners_.size(); }
  const std::vector<std::size_t>& offsets() const { return offsets_; }
  const std::vector<int>& partners() const { return partners_; }
  // The row (particle i) of each listed pair, for loops over pairs rather than rows.
  const std::vector<int>& pair_rows() const { return pair_rows_; }
  std::size_t builds() const { return builds_; }
  double skin() const { return skin_m_; }
  // Shaft end points at the last build: the reference of the rebuild criterion.
  const std::vector<Vec3>& end_a_at_build() const { return end_a_at_build_; }
  const std::vector<Vec3>& end_b_at_build() const { return end_b_at_build_; }
  // Puts back a list saved from end_*_at_build(), offsets() and partners() (checkpoints), so the
  // continued run rebuilds at the same steps and sums pairs in the same order.
  void restore(std::vector<std::size_t> offsets, std::vector<int> partners, std::vector<Vec3> end_a,
               std::vector<Vec3> end_b, double skin_m, std::size_t builds);

 private:
  std::vector<std::size_t> offsets_;
  std::vector<int> partners_;
  std::vector<int> pair_rows_;
  std::vector<Vec3> end_a_at_build_, end_b_at_build_;
  double skin_m_ = 0.0;
  std::size_t builds_ = 0;
  // Reused between builds so a rebuild does not allocate.
  void index_pair_rows();

  BinnedPoints binned_;
  std::vector<std::vector<int>> per_particle_;
};

}  // namespace fluidbed
