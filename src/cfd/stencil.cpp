#include "fluidbed/cfd/stencil.hpp"

#include <omp.h>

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
#pragma omp parallel for collapse(2) schedule(static)
  for (int k = 0; k < mz; ++k)
    for (int j = 0; j < my; ++j) apply_line(x, y, j, k);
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
  const int my = a.my, mz = a.mz;
  const std::size_t line = static_cast<std::size_t>(a.mx);
  const double tol2 = tolerance * tolerance;

#pragma omp parallel
  {
    TeamSum team(partial_.data(), omp_get_num_threads());
    double s0[3] = {0.0, 0.0, 0.0};  // b.b, r.r (= r0.r)
#pragma omp for collapse(2) schedule(static) nowait
    for (int k = 0; k < mz; ++k) {
      for (int j = 0; j < my; ++j) {
        a.apply_line(xs, r, j, k);
        const std::size_t row = a.index(0, j, k);
        for (std::size_t c = row; c < row + line; ++c) {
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
#pragma omp for collapse(2) schedule(static) nowait
      for (int k = 0; k < mz; ++k) {
        for (int j = 0; j < my; ++j) {
          a.apply_line(ph, v, j, k);
          const std::size_t row = a.index(0, j, k);
          for (std::size_t c = row; c < row + line; ++c) s1[0] += r0[c] * v[c];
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
#pragma omp for collapse(2) schedule(static) nowait
      for (int k = 0; k < mz; ++k) {
        for (int j = 0; j < my; ++j) {
          a.apply_line(sh, t, j, k);
          const std::size_t row = a.index(0, j, k);
          for (std::size_t c = row; c < row + line; ++c) {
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
