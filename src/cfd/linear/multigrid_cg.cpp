#include "fluidbed/cfd/linear/stencil7.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace fluidbed {

namespace {

constexpr int kSlot = 8;  // doubles per thread in the reduction buffer: one cache line each

// Team-wide sums inside one parallel region. Every thread adds its partials in the same (thread)
// order, so all threads hold bit-identical totals and take the same convergence branch. Two
// alternating buffers make a barrier-per-sum enough: a slot is rewritten only after the next sum's
// barrier, by which time every thread has read it.
class TeamSum {
 public:
  TeamSum(double* buffer, int threads) : buffer_(buffer), threads_(threads), tid_(omp_get_thread_num()) {}

  template <int N>
  void sum(double (&v)[N]) {
    static_assert(N <= kSlot, "too many values for one reduction slot");
    double* mine = slot(phase_, tid_);
    for (int m = 0; m < N; ++m) mine[m] = v[m];
#pragma omp barrier
    for (int m = 0; m < N; ++m) v[m] = 0.0;
    for (int t = 0; t < threads_; ++t) {
      const double* other = slot(phase_, t);
      for (int m = 0; m < N; ++m) v[m] += other[m];
    }
    phase_ ^= 1;
  }

 private:
  double* slot(int phase, int t) const {
    return buffer_ + (static_cast<std::size_t>(phase) * static_cast<std::size_t>(threads_) + static_cast<std::size_t>(t)) * kSlot;
  }
  double* buffer_;
  int threads_;
  int tid_;
  int phase_ = 0;
};

void ensure_reduction_buffer(std::vector<double>& buffer) {
  const std::size_t needed = 2 * kSlot * static_cast<std::size_t>(omp_get_max_threads());
  if (buffer.size() < needed) buffer.assign(needed, 0.0);
}

void ensure_size(std::vector<double>& v, std::size_t n) {
  if (v.size() != n) v.assign(n, 0.0);
}

}  // namespace

void Stencil7::resize(int mx_, int my_, int mz_) {
  mx = mx_;
  my = my_;
  mz = mz_;
  const std::size_t n = static_cast<std::size_t>(mx) * my * mz;
  for (auto* v : {&ap, &aw, &ae, &as, &an, &ab, &at, &b}) v->assign(n, 0.0);
  zeros_.assign(static_cast<std::size_t>(mx), 0.0);
  red_.assign(n, 0);
  for (int k = 0; k < mz; ++k)
    for (int j = 0; j < my; ++j)
      for (int i = 0; i < mx; ++i) red_[index(i, j, k)] = ((i + j + k) & 1) == 0 ? 1 : 0;
}

void Stencil7::apply_plane(const double* x, double* y, int k) const {
  if (k == 0 || k + 1 == mz || mx < 2 || my < 2) {
    for (int j = 0; j < my; ++j) apply_line(x, y, j, k);
    return;
  }
  const std::size_t sy = static_cast<std::size_t>(mx);
  const std::size_t sz = static_cast<std::size_t>(mx) * my;
  const std::size_t c0 = index(0, 0, k);
  const double* xc = x + c0;
  const double* p = ap.data() + c0;
  const double* w = aw.data() + c0;
  const double* e = ae.data() + c0;
  const double* s = as.data() + c0;
  const double* n = an.data() + c0;
  const double* bo = ab.data() + c0;
  const double* t = at.data() + c0;
  double* yc = y + c0;
  const std::ptrdiff_t dy = static_cast<std::ptrdiff_t>(sy), dz = static_cast<std::ptrdiff_t>(sz);
  const std::ptrdiff_t m = static_cast<std::ptrdiff_t>(sz);
#pragma omp simd
  for (std::ptrdiff_t q = 0; q < m; ++q) {
    yc[q] = p[q] * xc[q] - w[q] * xc[q - 1] - e[q] * xc[q + 1] - s[q] * xc[q - dy] - n[q] * xc[q + dy] -
            bo[q] * xc[q - dz] - t[q] * xc[q + dz];
  }
}

void Stencil7::apply_line(const double* x, double* y, int j, int k) const {
  const std::size_t row = index(0, j, k);
  const std::size_t sy = static_cast<std::size_t>(mx);
  const std::size_t sz = static_cast<std::size_t>(mx) * my;
  const double* xc = x + row;
  const double* xs = j > 0 ? xc - sy : zeros_.data();
  const double* xn = j + 1 < my ? xc + sy : zeros_.data();
  const double* xb = k > 0 ? xc - sz : zeros_.data();
  const double* xt = k + 1 < mz ? xc + sz : zeros_.data();
  const double* p = ap.data() + row;
  const double* w = aw.data() + row;
  const double* e = ae.data() + row;
  const double* s = as.data() + row;
  const double* n = an.data() + row;
  const double* bo = ab.data() + row;
  const double* t = at.data() + row;
  double* yc = y + row;
  auto core = [&](int i) { return p[i] * xc[i] - s[i] * xs[i] - n[i] * xn[i] - bo[i] * xb[i] - t[i] * xt[i]; };
  if (mx == 1) {
    yc[0] = core(0);
    return;
  }
  yc[0] = core(0) - e[0] * xc[1];
#pragma omp simd
  for (int i = 1; i < mx - 1; ++i) yc[i] = core(i) - w[i] * xc[i - 1] - e[i] * xc[i + 1];
  yc[mx - 1] = core(mx - 1) - w[mx - 1] * xc[mx - 2];
}

void Stencil7::apply(const double* x, double* y) const {
#pragma omp parallel for schedule(static)
  for (int k = 0; k < mz; ++k) apply_plane(x, y, k);
}

// ---------------------------------------------------------------------------------------------
// z-line preconditioned CG

void ZLineCg::factorize(const Stencil7& a) {
  const std::size_t n = a.size();
  ensure_size(cp_, n);
  ensure_size(inv_, n);
  const std::size_t sz = static_cast<std::size_t>(a.mx) * a.my;
#pragma omp parallel for schedule(static)
  for (int j = 0; j < a.my; ++j) {
    for (int k = 0; k < a.mz; ++k) {
      const std::size_t row = a.index(0, j, k);
      for (int i = 0; i < a.mx; ++i) {
        const std::size_t c = row + static_cast<std::size_t>(i);
        const double denom = k > 0 ? a.ap[c] - a.ab[c] * cp_[c - sz] : a.ap[c];
        inv_[c] = 1.0 / denom;
        cp_[c] = a.at[c] * inv_[c];
      }
    }
  }
}

void ZLineCg::precondition_slab(const Stencil7& a, int j, const double* r, double* z) const {
  const std::size_t sz = static_cast<std::size_t>(a.mx) * a.my;
  const int mx = a.mx;
  {
    const std::size_t row = a.index(0, j, 0);
#pragma omp simd
    for (int i = 0; i < mx; ++i) z[row + i] = r[row + i] * inv_[row + i];
  }
  for (int k = 1; k < a.mz; ++k) {
    const std::size_t row = a.index(0, j, k);
    const double* ab = a.ab.data() + row;
    const double* iv = inv_.data() + row;
    const double* rr = r + row;
    double* zc = z + row;
    const double* zb = zc - sz;
#pragma omp simd
    for (int i = 0; i < mx; ++i) zc[i] = (rr[i] + ab[i] * zb[i]) * iv[i];
  }
  for (int k = a.mz - 2; k >= 0; --k) {
    const std::size_t row = a.index(0, j, k);
    const double* cp = cp_.data() + row;
    double* zc = z + row;
    const double* zt = zc + sz;
#pragma omp simd
    for (int i = 0; i < mx; ++i) zc[i] += cp[i] * zt[i];
  }
}

SolveStats ZLineCg::solve(const Stencil7& a, std::vector<double>& x, double tolerance, int max_iterations) {
  const std::size_t n = a.size();
  ensure_size(r_, n);
  ensure_size(z_, n);
  ensure_size(p_, n);
  ensure_size(q_, n);
  ensure_reduction_buffer(partial_);
  SolveStats stats;
  double* xs = x.data();
  double* r = r_.data();
  double* z = z_.data();
  double* p = p_.data();
  double* q = q_.data();
  const int mx = a.mx, my = a.my, mz = a.mz;
  const double tol2 = tolerance * tolerance;

#pragma omp parallel
  {
    TeamSum team(partial_.data(), omp_get_num_threads());
    // r = b - A x, z = M^-1 r, p = z
    double s0[3] = {0.0, 0.0, 0.0};  // b.b, r.r, r.z
#pragma omp for schedule(static) nowait
    for (int j = 0; j < my; ++j) {
      for (int k = 0; k < mz; ++k) {
        a.apply_line(xs, r, j, k);
        const std::size_t row = a.index(0, j, k);
        for (int i = 0; i < mx; ++i) {
          const std::size_t c = row + static_cast<std::size_t>(i);
          r[c] = a.b[c] - r[c];
          s0[0] += a.b[c] * a.b[c];
          s0[1] += r[c] * r[c];
        }
      }
      precondition_slab(a, j, r, z);
      for (int k = 0; k < mz; ++k) {
        const std::size_t row = a.index(0, j, k);
        for (int i = 0; i < mx; ++i) {
          const std::size_t c = row + static_cast<std::size_t>(i);
          s0[2] += r[c] * z[c];
          p[c] = z[c];
        }
      }
    }
    team.sum(s0);
    const double bb = s0[0];
    double rr = s0[1];
    double rz = s0[2];
    int it = 0;
    if (bb == 0.0) {
      // The solution of A x = 0 is x = 0 (A is non-singular).
#pragma omp for schedule(static)
      for (std::size_t c = 0; c < n; ++c) xs[c] = 0.0;
      rr = 0.0;
    } else {
      while (rr > tol2 * bb && it < max_iterations) {
        ++it;
        double s1[1] = {0.0};
#pragma omp for schedule(static) nowait
        for (int j = 0; j < my; ++j) {
          for (int k = 0; k < mz; ++k) {
            a.apply_line(p, q, j, k);
            const std::size_t row = a.index(0, j, k);
            for (int i = 0; i < mx; ++i) s1[0] += p[row + i] * q[row + i];
          }
        }
        team.sum(s1);
        if (!(s1[0] > 0.0) || !std::isfinite(s1[0])) break;  // matrix not SPD (or NaN): not converged
        const double alpha = rz / s1[0];
        double s2[2] = {0.0, 0.0};  // r.r, r.z
#pragma omp for schedule(static) nowait
        for (int j = 0; j < my; ++j) {
          for (int k = 0; k < mz; ++k) {
            const std::size_t row = a.index(0, j, k);
            for (int i = 0; i < mx; ++i) {
              const std::size_t c = row + static_cast<std::size_t>(i);
              xs[c] += alpha * p[c];
              r[c] -= alpha * q[c];
              s2[0] += r[c] * r[c];
            }
          }
          precondition_slab(a, j, r, z);
          for (int k = 0; k < mz; ++k) {
            const std::size_t row = a.index(0, j, k);
            for (int i = 0; i < mx; ++i) s2[1] += r[row + i] * z[row + i];
          }
        }
        team.sum(s2);
        rr = s2[0];
        if (rr <= tol2 * bb) break;
        const double beta = s2[1] / rz;
        rz = s2[1];
#pragma omp for schedule(static)
        for (int j = 0; j < my; ++j) {
          for (int k = 0; k < mz; ++k) {
            const std::size_t row = a.index(0, j, k);
            for (int i = 0; i < mx; ++i) p[row + i] = z[row + i] + beta * p[row + i];
          }
        }
      }
    }
#pragma omp single
    {
      stats.iterations = it;
      stats.residual = bb == 0.0 ? 0.0 : std::sqrt(rr / bb);
      stats.converged = bb == 0.0 || rr <= tol2 * bb;
    }
  }
  return stats;
}

// ---------------------------------------------------------------------------------------------
// Jacobi BiCGSTAB

SolveStats JacobiBicgstab::solve(const Stencil7& a, std::vector<double>& x, double tolerance, int max_iterations) {
  const std::size_t n = a.size();
  for (auto* v : {&r_, &r0_, &p_, &v_, &s_, &t_, &ph_, &sh_, &dinv_}) ensure_size(*v, n);
  ensure_reduction_buffer(partial_);
  SolveStats stats;
  double* xs = x.data();
  double *r = r_.data(), *r0 = r0_.data(), *p = p_.data(), *v = v_.data(), *s = s_.data(), *t = t_.data();
  double *ph = ph_.data(), *sh = sh_.data(), *dinv = dinv_.data();
  const int mz = a.mz;
  const std::size_t plane = static_cast<std::size_t>(a.mx) * static_cast<std::size_t>(a.my);
  const double tol2 = tolerance * tolerance;

#pragma omp parallel
  {
    TeamSum team(partial_.data(), omp_get_num_threads());
    double s0[3] = {0.0, 0.0, 0.0};  // b.b, r.r (= r0.r)
#pragma omp for schedule(static) nowait
    for (int k = 0; k < mz; ++k) {
      {
        a.apply_plane(xs, r, k);
        const std::size_t row = a.index(0, 0, k);
        for (std::size_t c = row; c < row + plane; ++c) {
          r[c] = a.b[c] - r[c];
          r0[c] = r[c];
          p[c] = 0.0;
          v[c] = 0.0;
          dinv[c] = 1.0 / a.ap[c];
          s0[0] += a.b[c] * a.b[c];
          s0[1] += r[c] * r[c];
        }
      }
    }
    team.sum(s0);
    const double bb = s0[0];
    double rr = s0[1];
    double r0r = s0[1];
    double rho = 1.0, alpha = 1.0, omega = 1.0;
    int it = 0;
    bool done = bb == 0.0 || rr <= tol2 * bb;
    if (bb == 0.0) {
#pragma omp for schedule(static)
      for (std::size_t c = 0; c < n; ++c) xs[c] = 0.0;
      rr = 0.0;
    }
    while (!done && it < max_iterations) {
      ++it;
      const double rho_new = r0r;
      if (rho_new == 0.0 || omega == 0.0) break;  // breakdown: reported as not converged
      const double beta = (rho_new / rho) * (alpha / omega);
      rho = rho_new;
#pragma omp for schedule(static)
      for (std::size_t c = 0; c < n; ++c) {
        p[c] = r[c] + beta * (p[c] - omega * v[c]);
        ph[c] = dinv[c] * p[c];
      }
      double s1[1] = {0.0};
#pragma omp for schedule(static) nowait
      for (int k = 0; k < mz; ++k) {
        {
          a.apply_plane(ph, v, k);
          const std::size_t row = a.index(0, 0, k);
          for (std::size_t c = row; c < row + plane; ++c) s1[0] += r0[c] * v[c];
        }
      }
      team.sum(s1);
      if (!(std::abs(s1[0]) > 0.0) || !std::isfinite(s1[0])) break;  // breakdown: not converged
      alpha = rho / s1[0];
      double s2[1] = {0.0};
#pragma omp for schedule(static) nowait
      for (std::size_t c = 0; c < n; ++c) {
        s[c] = r[c] - alpha * v[c];
        sh[c] = dinv[c] * s[c];
        s2[0] += s[c] * s[c];
      }
      team.sum(s2);
      if (s2[0] <= tol2 * bb) {
#pragma omp for schedule(static)
        for (std::size_t c = 0; c < n; ++c) xs[c] += alpha * ph[c];
        rr = s2[0];
        done = true;
        break;
      }
      double s3[2] = {0.0, 0.0};  // t.s, t.t
#pragma omp for schedule(static) nowait
      for (int k = 0; k < mz; ++k) {
        {
          a.apply_plane(sh, t, k);
          const std::size_t row = a.index(0, 0, k);
          for (std::size_t c = row; c < row + plane; ++c) {
            s3[0] += t[c] * s[c];
            s3[1] += t[c] * t[c];
          }
        }
      }
      team.sum(s3);
      omega = s3[1] > 0.0 ? s3[0] / s3[1] : 0.0;
      double s4[2] = {0.0, 0.0};  // r.r, r0.r
#pragma omp for schedule(static) nowait
      for (std::size_t c = 0; c < n; ++c) {
        xs[c] += alpha * ph[c] + omega * sh[c];
        r[c] = s[c] - omega * t[c];
        s4[0] += r[c] * r[c];
        s4[1] += r0[c] * r[c];
      }
      team.sum(s4);
      rr = s4[0];
      r0r = s4[1];
      done = rr <= tol2 * bb;
    }
#pragma omp single
    {
      stats.iterations = it;
      stats.residual = bb == 0.0 ? 0.0 : std::sqrt(rr / bb);
      stats.converged = bb == 0.0 || rr <= tol2 * bb;
    }
  }
  return stats;
}

}  // namespace fluidbed

namespace fluidbed {

void Stencil7::residual(const double* bv, const double* x, double* r) const {
  const std::size_t sz = static_cast<std::size_t>(mx) * my;
#pragma omp parallel for schedule(static) if (mx * my * mz > 4096)
  for (int k = 0; k < mz; ++k) {
    apply_plane(x, r, k);
    const std::size_t c0 = index(0, 0, k);
#pragma omp simd
    for (std::size_t c = c0; c < c0 + sz; ++c) r[c] = bv[c] - r[c];
  }
}

void Stencil7::gauss_seidel_color(const double* bv, double* x, int color) const {
  const std::size_t sy = static_cast<std::size_t>(mx);
  const std::size_t sz = static_cast<std::size_t>(mx) * my;
  const bool flat = mx >= 2 && my >= 2;
  const unsigned char want = color == 0 ? 1 : 0;
#pragma omp parallel for schedule(static) if (mx * my * mz > 4096)
  for (int k = 0; k < mz; ++k) {
    if (flat && k > 0 && k + 1 < mz) {
      // Every cell's update computed, only this colour's stored: the neighbours it reads are of the
      // other colour (or carry a zero coefficient where the flat index wraps around a row), which
      // this half-sweep does not change, so the lanes are independent.
      const std::size_t c0 = index(0, 0, k);
      double* xc = x + c0;
      const double* b_ = bv + c0;
      const double* p_ = ap.data() + c0;
      const double* w_ = aw.data() + c0;
      const double* e_ = ae.data() + c0;
      const double* s_ = as.data() + c0;
      const double* n_ = an.data() + c0;
      const double* bo_ = ab.data() + c0;
      const double* t_ = at.data() + c0;
      const unsigned char* red = red_.data() + c0;
      const std::ptrdiff_t dy = static_cast<std::ptrdiff_t>(sy), dz = static_cast<std::ptrdiff_t>(sz);
      const std::ptrdiff_t m = static_cast<std::ptrdiff_t>(sz);
#pragma omp simd
      for (std::ptrdiff_t q = 0; q < m; ++q) {
        const double v = (b_[q] + w_[q] * xc[q - 1] + e_[q] * xc[q + 1] + s_[q] * xc[q - dy] + n_[q] * xc[q + dy] +
                          bo_[q] * xc[q - dz] + t_[q] * xc[q + dz]) /
                         p_[q];
        if (red[q] == want) xc[q] = v;  // a masked store: never touch the other colour
      }
      continue;
    }
    for (int j = 0; j < my; ++j) {
      const std::size_t row = index(0, j, k);
      double* xc = x + row;
      const double* xs = j > 0 ? xc - sy : zeros_.data();
      const double* xn = j + 1 < my ? xc + sy : zeros_.data();
      const double* xb = k > 0 ? xc - sz : zeros_.data();
      const double* xt = k + 1 < mz ? xc + sz : zeros_.data();
      const double* b_ = bv + row;
      const double* p_ = ap.data() + row;
      const double* w_ = aw.data() + row;
      const double* e_ = ae.data() + row;
      const double* s_ = as.data() + row;
      const double* n_ = an.data() + row;
      const double* bo_ = ab.data() + row;
      const double* t_ = at.data() + row;
      auto vertical = [&](int i) { return b_[i] + s_[i] * xs[i] + n_[i] * xn[i] + bo_[i] * xb[i] + t_[i] * xt[i]; };
      const int first = (color + j + k) & 1;
      if (mx == 1) {
        if (first == 0) xc[0] = vertical(0) / p_[0];
        continue;
      }
      int i = first;
      if (i == 0) {
        xc[0] = (vertical(0) + e_[0] * xc[1]) / p_[0];
        i = 2;
      }
      // Interior cells of this colour: both x-neighbours exist, no branches.
      for (; i < mx - 1; i += 2) xc[i] = (vertical(i) + w_[i] * xc[i - 1] + e_[i] * xc[i + 1]) / p_[i];
      if (i == mx - 1) xc[i] = (vertical(i) + w_[i] * xc[i - 1]) / p_[i];
    }
  }
}

namespace {

inline int coarse_size(int m) { return (m + 1) / 2; }

// Galerkin coarse operator for piecewise-constant aggregation of 2x2x2 fine cells.
void galerkin(const Stencil7& f, Stencil7& c) {
#pragma omp parallel for schedule(static) if (f.size() > 4096)
  for (int K = 0; K < c.mz; ++K)
    for (int J = 0; J < c.my; ++J)
      for (int I = 0; I < c.mx; ++I) {
        const std::size_t C = c.index(I, J, K);
        double ap = 0, aw = 0, ae = 0, as = 0, an = 0, ab = 0, at = 0;
        for (int k = 2 * K; k < std::min(2 * K + 2, f.mz); ++k)
          for (int j = 2 * J; j < std::min(2 * J + 2, f.my); ++j)
            for (int i = 2 * I; i < std::min(2 * I + 2, f.mx); ++i) {
              const std::size_t F = f.index(i, j, k);
              ap += f.ap[F];
              // A coupling to a fine neighbour in the same aggregate is internal to the coarse
              // cell (it cancels against the diagonal); otherwise it couples the coarse cells.
              if ((i & 1) == 0) aw += f.aw[F]; else ap -= f.aw[F];
              if ((i & 1) == 1 || i + 1 == f.mx) ae += f.ae[F]; else ap -= f.ae[F];
              if ((j & 1) == 0) as += f.as[F]; else ap -= f.as[F];
              if ((j & 1) == 1 || j + 1 == f.my) an += f.an[F]; else ap -= f.an[F];
              if ((k & 1) == 0) ab += f.ab[F]; else ap -= f.ab[F];
              if ((k & 1) == 1 || k + 1 == f.mz) at += f.at[F]; else ap -= f.at[F];
            }
        c.ap[C] = ap;
        c.aw[C] = aw;
        c.ae[C] = ae;
        c.as[C] = as;
        c.an[C] = an;
        c.ab[C] = ab;
        c.at[C] = at;
      }
}

void restrict_sum(const Stencil7& f, const double* r, const Stencil7& c, double* b) {
#pragma omp parallel for schedule(static) if (f.size() > 4096)
  for (int K = 0; K < c.mz; ++K)
    for (int J = 0; J < c.my; ++J)
      for (int I = 0; I < c.mx; ++I) {
        double s = 0.0;
        for (int k = 2 * K; k < std::min(2 * K + 2, f.mz); ++k)
          for (int j = 2 * J; j < std::min(2 * J + 2, f.my); ++j)
            for (int i = 2 * I; i < std::min(2 * I + 2, f.mx); ++i) s += r[f.index(i, j, k)];
        b[c.index(I, J, K)] = s;
      }
}

void prolong_add(const Stencil7& c, const double* xc, const Stencil7& f, double* x, double scale) {
#pragma omp parallel for collapse(2) schedule(static) if (f.size() > 4096)
  for (int k = 0; k < f.mz; ++k)
    for (int j = 0; j < f.my; ++j) {
      const std::size_t row = f.index(0, j, k);
      const std::size_t crow = c.index(0, j / 2, k / 2);
      for (int i = 0; i < f.mx; ++i) x[row + i] += scale * xc[crow + i / 2];
    }
}

}  // namespace

void MultigridCg::factorize(const Stencil7& a) {
  // Build (once per shape) the chain of coarse grids down to one cell.
  int mx = a.mx, my = a.my, mz = a.mz;
  std::size_t n_levels = 0;
  while (mx * my * mz > 1) {
    mx = coarse_size(mx);
    my = coarse_size(my);
    mz = coarse_size(mz);
    ++n_levels;
  }
  if (levels_.size() != n_levels || (n_levels > 0 && levels_[0].a.mx != coarse_size(a.mx))) {
    levels_.assign(n_levels, Level{});
    mx = a.mx;
    my = a.my;
    mz = a.mz;
    for (Level& l : levels_) {
      mx = coarse_size(mx);
      my = coarse_size(my);
      mz = coarse_size(mz);
      l.a.resize(mx, my, mz);
      l.x.assign(l.a.size(), 0.0);
      l.b.assign(l.a.size(), 0.0);
      l.r.assign(l.a.size(), 0.0);
    }
  }
  const Stencil7* f = &a;
  for (Level& l : levels_) {
    galerkin(*f, l.a);
    f = &l.a;
  }
}

// One V-cycle for A x = b from x = 0; r_fine is scratch of the fine size.
void MultigridCg::vcycle(const Stencil7& a, const double* b, double* x, std::vector<double>& r, std::size_t level) {
  const std::size_t n = a.size();
  if (level == levels_.size()) {  // a single cell
    x[0] = b[0] / a.ap[0];
    return;
  }
  for (std::size_t c = 0; c < n; ++c) x[c] = 0.0;
  a.gauss_seidel_color(b, x, 0);
  a.gauss_seidel_color(b, x, 1);
  a.residual(b, x, r.data());
  Level& coarse = levels_[level];
  restrict_sum(a, r.data(), coarse.a, coarse.b.data());
  vcycle(coarse.a, coarse.b.data(), coarse.x.data(), coarse.r, level + 1);
  prolong_add(coarse.a, coarse.x.data(), a, x, coarse_scale_);
  a.gauss_seidel_color(b, x, 1);
  a.gauss_seidel_color(b, x, 0);
}

SolveStats MultigridCg::solve(const Stencil7& a, std::vector<double>& x, double tolerance, int max_iterations) {
  const std::size_t n = a.size();
  ensure_size(r_, n);
  ensure_size(z_, n);
  ensure_size(p_, n);
  ensure_size(q_, n);
  ensure_size(rl_, n);
  double* xs = x.data();
  double *r = r_.data(), *z = z_.data(), *p = p_.data(), *q = q_.data();
  SolveStats stats;
  a.residual(a.b.data(), xs, r);
  double bb = 0.0, rr = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : bb, rr)
  for (std::size_t c = 0; c < n; ++c) {
    bb += a.b[c] * a.b[c];
    rr += r[c] * r[c];
  }
  const double tol2 = tolerance * tolerance;
  if (bb == 0.0) {
    std::fill(x.begin(), x.end(), 0.0);
    stats.converged = true;
    return stats;
  }
  int it = 0;
  if (rr > tol2 * bb) {
    vcycle(a, r, z, rl_, 0);
    double rz = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : rz)
    for (std::size_t c = 0; c < n; ++c) {
      p[c] = z[c];
      rz += r[c] * z[c];
    }
    while (it < max_iterations) {
      ++it;
      a.apply(p, q);
      double pq = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : pq)
      for (std::size_t c = 0; c < n; ++c) pq += p[c] * q[c];
      if (!(pq > 0.0) || !std::isfinite(pq)) break;  // not SPD (or NaN): not converged
      const double alpha = rz / pq;
      rr = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : rr)
      for (std::size_t c = 0; c < n; ++c) {
        xs[c] += alpha * p[c];
        r[c] -= alpha * q[c];
        rr += r[c] * r[c];
      }
      if (rr <= tol2 * bb) break;
      vcycle(a, r, z, rl_, 0);
      double rz_new = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : rz_new)
      for (std::size_t c = 0; c < n; ++c) rz_new += r[c] * z[c];
      const double beta = rz_new / rz;
      rz = rz_new;
#pragma omp parallel for schedule(static)
      for (std::size_t c = 0; c < n; ++c) p[c] = z[c] + beta * p[c];
    }
  }
  stats.iterations = it;
  stats.residual = std::sqrt(rr / bb);
  stats.converged = rr <= tol2 * bb;
  return stats;
}

}  // namespace fluidbed
