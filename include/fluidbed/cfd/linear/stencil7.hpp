#pragma once
// Seven-point linear systems on a box of mx x my x mz unknowns (x fastest) and the two Krylov
// solvers the gas phase uses on them. A row reads
//     ap x_P - aw x_W - ae x_E - as x_S - an x_N - ab x_B - at x_T = b
// where a coefficient pointing outside the box must be zero. All work arrays are sized once, so a
// solve allocates nothing.
#include <cstddef>
#include <vector>

namespace fluidbed {

struct Stencil7 {
  int mx = 0, my = 0, mz = 0;
  std::vector<double> ap, aw, ae, as, an, ab, at, b;

  void resize(int mx_, int my_, int mz_);
  std::size_t size() const { return ap.size(); }
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(mx) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(my) * k);
  }
  // y = A x on the rows of one x-line (j,k). Not parallel itself: callers split the lines.
  void apply_line(const double* x, double* y, int j, int k) const;
  // y = A x on the rows of one z-plane k. Interior planes run as one flat, vectorised loop: the
  // coefficients that point out of the box are zero, so reading the wrapped-around neighbour
  // (always inside the array there) changes nothing.
  void apply_plane(const double* x, double* y, int k) const;
  // y = A x, OpenMP-parallel.
  void apply(const double* x, double* y) const;
  // r = b - A x, OpenMP-parallel.
  void residual(const double* b, const double* x, double* r) const;
  // One Gauss-Seidel half-sweep over the cells with (i+j+k) % 2 == color; cells of one colour do
  // not couple, so the half-sweep is parallel and its result independent of the thread count.
  void gauss_seidel_color(const double* b, double* x, int color) const;

 private:
  std::vector<double> zeros_;  // stands in for the missing neighbour line at the box edges
  std::vector<unsigned char> red_;  // 1 where (i+j+k) % 2 == 0
};

struct SolveStats {
  int iterations = 0;
  double residual = 0.0;  // ||b - A x||_2 / ||b||_2 at exit
  bool converged = false;
};

// Conjugate gradients for a symmetric positive definite Stencil7, preconditioned by the exact
// solution of the tridiagonal system along every z-line (z-line block Jacobi). The gas pressure
// problem is strongly anisotropic in its coupling range (a tall column, Dirichlet only at the
// top): the z-lines carry the long-range part, which plain Jacobi would need O(nz) iterations for.
class ZLineCg {
 public:
  void factorize(const Stencil7& a);  // once per matrix; solves reuse it
  SolveStats solve(const Stencil7& a, std::vector<double>& x, double tolerance, int max_iterations);

 private:
  void precondition_slab(const Stencil7& a, int j, const double* r, double* z) const;
  std::vector<double> cp_, inv_, r_, z_, p_, q_, partial_;
};

// Conjugate gradients preconditioned by one geometric multigrid V-cycle: cells aggregated 2x2x2
// (any size: an odd last cell stays alone) down to a single cell, Galerkin coarse operators
// (P^T A P with piecewise-constant P, so variable coefficients are inherited exactly and every
// level stays SPD), symmetric red-black Gauss-Seidel smoothing (red-black before, black-red after),
// which keeps the preconditioner symmetric as CG needs. Iteration counts are nearly independent of
// the grid size, unlike any single-level preconditioner.
class MultigridCg {
 public:
  void factorize(const Stencil7& a);
  SolveStats solve(const Stencil7& a, std::vector<double>& x, double tolerance, int max_iterations);
  int levels() const { return static_cast<int>(levels_.size()) + 1; }

 private:
  struct Level {
    Stencil7 a;
    std::vector<double> x, b, r;
  };
  void vcycle(const Stencil7& fine, const double* b, double* x, std::vector<double>& r_fine, std::size_t level);
  // Over-correction of the piecewise-constant coarse correction, which on its own undershoots
  // smooth errors (it halves the iteration count; CG keeps any remaining misfit harmless).
  double coarse_scale_ = 1.7;
 public:
  void set_coarse_scale(double s) { coarse_scale_ = s; }

 private:
  std::vector<Level> levels_;  // coarse levels; the fine level is the caller's matrix
  std::vector<double> r_, z_, p_, q_, rl_;
};

// BiCGSTAB with point-Jacobi preconditioning, for the (non-symmetric, upwinded) momentum systems.
class JacobiBicgstab {
 public:
  SolveStats solve(const Stencil7& a, std::vector<double>& x, double tolerance, int max_iterations);

 private:
  std::vector<double> r_, r0_, p_, v_, s_, t_, ph_, sh_, dinv_, partial_;
};

}  // namespace fluidbed
