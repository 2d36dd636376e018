#include "fluidbed/dem/pair_contacts.hpp"

#include <cmath>

#include "fluidbed/core/simd_dispatch.hpp"
#include "fluidbed/dem/segment_distance.hpp"

namespace fluidbed {

FLUIDBED_DISPATCHED
void fine_search(const double* __restrict x, const double* __restrict u, double half, const int* __restrict rows,
                 const int* __restrict partners, std::size_t first, std::size_t count, ContactBatch& batch) {
  double* __restrict t1 = batch.t1.data();
  double* __restrict t2 = batch.t2.data();
  double* __restrict d2 = batch.distance_sq.data();
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q) {
    const std::size_t i = 3 * static_cast<std::size_t>(rows[first + q]);
    const std::size_t j = 3 * static_cast<std::size_t>(partners[first + q]);
    shaft_closest_points(x[j] - x[i], x[j + 1] - x[i + 1], x[j + 2] - x[i + 2], u[i], u[i + 1], u[i + 2], half, u[j],
                         u[j + 1], u[j + 2], half, t1[q], t2[q], d2[q]);
  }
}

FLUIDBED_DISPATCHED
void contact_geometry(const double* __restrict x, const double* __restrict u, const double* __restrict v,
                      const double* __restrict w, const double* __restrict spring, const int* __restrict rows,
                      const int* __restrict partners, std::size_t first, double range, ContactBatch& b,
                      std::size_t count) {
  const std::size_t* __restrict pair = b.pair.data();
  const double* __restrict t1 = b.t1.data();
  const double* __restrict t2 = b.t2.data();
  const double* __restrict d2 = b.distance_sq.data();
  double *__restrict nx = b.nx.data(), *__restrict ny = b.ny.data(), *__restrict nz = b.nz.data();
  double* __restrict overlap = b.overlap.data();
  double *__restrict ax_i = b.ax_i.data(), *__restrict ay_i = b.ay_i.data(), *__restrict az_i = b.az_i.data();
  double *__restrict ax_j = b.ax_j.data(), *__restrict ay_j = b.ay_j.data(), *__restrict az_j = b.az_j.data();
  double *__restrict vx = b.vx.data(), *__restrict vy = b.vy.data(), *__restrict vz = b.vz.data();
  double *__restrict sx = b.sx.data(), *__restrict sy = b.sy.data(), *__restrict sz = b.sz.data();
  const double touching_normal = 1e-12 * range;
#pragma omp simd
  for (std::size_t c = 0; c < count; ++c) {
    const std::size_t k = pair[c], q = k - first;
    const std::size_t i = 3 * static_cast<std::size_t>(rows[k]), j = 3 * static_cast<std::size_t>(partners[k]);
    // Closest points of the shafts; the contact point is their midpoint.
    const double si_x = x[i] + t1[q] * u[i], si_y = x[i + 1] + t1[q] * u[i + 1], si_z = x[i + 2] + t1[q] * u[i + 2];
    const double sj_x = x[j] + t2[q] * u[j], sj_y = x[j + 1] + t2[q] * u[j + 1], sj_z = x[j + 2] + t2[q] * u[j + 2];
    const double distance = std::sqrt(d2[q]);
    const double inverse = 1.0 / (distance > touching_normal ? distance : 1.0);
    nx[c] = (sj_x - si_x) * inverse;
    ny[c] = (sj_y - si_y) * inverse;
    nz[c] = (sj_z - si_z) * inverse;
    overlap[c] = range - distance;
    const double cx = 0.5 * (si_x + sj_x), cy = 0.5 * (si_y + sj_y), cz = 0.5 * (si_z + sj_z);
    const double aix = cx - x[i], aiy = cy - x[i + 1], aiz = cz - x[i + 2];
    const double ajx = cx - x[j], ajy = cy - x[j + 1], ajz = cz - x[j + 2];
    ax_i[c] = aix, ay_i[c] = aiy, az_i[c] = aiz;
    ax_j[c] = ajx, ay_j[c] = ajy, az_j[c] = ajz;
    // (v_i + w_i x arm_i) - (v_j + w_j x arm_j)
    vx[c] = (v[i] + (w[i + 1] * aiz - w[i + 2] * aiy)) - (v[j] + (w[j + 1] * ajz - w[j + 2] * ajy));
    vy[c] = (v[i + 1] + (w[i + 2] * aix - w[i] * aiz)) - (v[j + 1] + (w[j + 2] * ajx - w[j] * ajz));
    vz[c] = (v[i + 2] + (w[i] * aiy - w[i + 1] * aix)) - (v[j + 2] + (w[j] * ajy - w[j + 1] * ajx));
    sx[c] = spring[3 * k], sy[c] = spring[3 * k + 1], sz[c] = spring[3 * k + 2];
  }
}

}  // namespace fluidbed
