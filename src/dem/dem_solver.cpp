#include "fluidbed/dem/dem_solver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fluidbed/dem/integrator.hpp"
#include "fluidbed/dem/segment_distance.hpp"

namespace fluidbed {

DemSettings DemSettings::from_config(const Config& config) {
  DemSettings s;
  s.box_m = config.box_m;
  s.gravity_m_s2 = config.gravity_m_s2;
  s.shape = config.shape;
  s.contact = config.dem.contact;
  s.dt_s = config.dem.dt_s;
  s.skin_m = config.dem.neighbor.skin_m;
  return s;
}

DemSolver::DemSolver(const DemSettings& settings)
    : settings_(settings), law_(make_contact_law(settings.contact, settings.shape.mass())) {}

void DemSolver::initialize(ParticleState& p) {
  wall_spring_.assign(p.size() * kWallSlotsPerParticle, Vec3::Zero());
  external_force_.resize(p.size(), Vec3::Zero());
  neighbors_ = NeighborList();
  pair_spring_.clear();
  update_axes(p);
  update_neighbors(p);
  // No earlier force is known to extrapolate the dashpot velocities with.
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.force[i].setZero();
    p.torque[i].setZero();
  }
  compute_forces(p);
}

void DemSolver::step(ParticleState& p) {
  const double dt = settings_.dt_s;
  half_kick(p, settings_.shape, dt);
  drift_and_rotate(p, settings_.shape, dt);
  update_axes(p);
  update_neighbors(p);
  compute_forces(p);
  half_kick(p, settings_.shape, dt);
}

void DemSolver::update_axes(const ParticleState& p) {
  const std::size_t n = p.size();
  axes_.resize(n);
#pragma omp parallel for schedule(static) if (n > kParallelMinParticles)
  for (std::size_t i = 0; i < n; ++i) axes_[i] = p.axis(i);
}

void DemSolver::update_neighbors(ParticleState& p) {
  if (!neighbors_.needs_rebuild(p, axes_, settings_.shape)) return;
  // Carry each surviving pair's tangential spring over to the new list: both lists are sorted by
  // partner within each particle, so a merge finds them.
  const bool had_list = neighbors_.offsets().size() == p.size() + 1;
  previous_offsets_ = neighbors_.offsets();
  previous_partners_ = neighbors_.partners();
  previous_spring_.swap(pair_spring_);
  neighbors_.build(p, axes_, settings_.shape, settings_.box_m, settings_.skin_m);
  const std::size_t n = p.size();
  pair_spring_.assign(neighbors_.pair_count(), Vec3::Zero());
  if (had_list) {
    const auto& new_partners = neighbors_.partners();
#pragma omp parallel for schedule(static) if (n > kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t a = previous_offsets_[i];
      const std::size_t a_end = previous_offsets_[i + 1];
      for (std::size_t b = neighbors_.begin(i); b < neighbors_.begin(i + 1); ++b) {
        while (a < a_end && previous_partners_[a] < new_partners[b]) ++a;
        if (a < a_end && previous_partners_[a] == new_partners[b]) pair_spring_[b] = previous_spring_[a];
      }
    }
  }
  pair_force_.resize(neighbors_.pair_count());
  pair_torque_i_.resize(neighbors_.pair_count());
  pair_torque_j_.resize(neighbors_.pair_count());
  pair_touching_.resize(neighbors_.pair_count());
}

void DemSolver::compute_forces(ParticleState& p) {
  const std::size_t n = p.size();
  const Spherocylinder& shape = settings_.shape;
  const double half = 0.5 * shape.shaft_length_m;
  const double contact_range = 2.0 * shape.radius_m;
  const double dt = settings_.dt_s;
  const Vec3 weight = shape.mass() * settings_.gravity_m_s2;
  const auto& partners = neighbors_.partners();
  const ContactCoefficients& law = law_.particle;
  double max_overlap = 0.0;
  std::size_t contacts = 0;

  // Between the kicks the velocities lag the positions by half a step; the dashpots see them
  // extrapolated to the force time with the last force, which keeps the restitution second-order
  // accurate in dt (with the lagging velocity, e_n = 0.5 comes out 3.5 % high at 30 steps per contact).
  contact_velocity_.resize(n);
  contact_angular_velocity_.resize(n);
  const double half_dt_over_m = 0.5 * dt / shape.mass();
  const InverseInertia inverse_inertia(shape);
#pragma omp parallel for schedule(static) if (n > kParallelMinParticles)
  for (std::size_t i = 0; i < n; ++i) {
    contact_velocity_[i] = p.velocity[i] + half_dt_over_m * p.force[i];
    contact_angular_velocity_[i] =
        angular_velocity(p.angular_momentum[i] + 0.5 * dt * p.torque[i], axes_[i], inverse_inertia);
  }
  // Centres farther apart than L + 2R cannot touch, whatever the orientations: a cheap test that
  // spares the segment distance for the listed pairs that are not (yet) in contact.
  const double reach = shape.shaft_length_m + contact_range;
  const double reach_sq = reach * reach;

#pragma omp parallel for schedule(dynamic, 64) if (n > kParallelMinParticles) reduction(max : max_overlap) reduction(+ : contacts)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& xi = p.position[i];
    const Vec3& ui = axes_[i];
    const Vec3& wi = contact_angular_velocity_[i];
    for (std::size_t k = neighbors_.begin(i); k < neighbors_.begin(i + 1); ++k) {
      const int j = partners[k];
      const Vec3& xj = p.position[j];
      const Vec3& uj = axes_[j];
      const bool may_touch = (xj - xi).squaredNorm() < reach_sq;
      const auto cp = may_touch ? segment_closest_points(xi, ui, half, xj, uj, half) : SegmentClosestPoints{0, 0, reach_sq};
      if (cp.distance_squared >= contact_range * contact_range) {
        pair_spring_[k].setZero();  // contact ended (or never began): its history is dropped
        pair_touching_[k] = 0;
        continue;
      }
      const Vec3 si = xi + cp.t1 * ui;
      const Vec3 sj = xj + cp.t2 * uj;
      Vec3 normal = sj - si;
      const double distance = std::sqrt(cp.distance_squared);
      if (distance > 1e-12 * contact_range) {
        normal /= distance;
      } else {
        // Shafts intersect: the only meaningful normal is across both axes (or any, if parallel).
        normal = ui.cross(uj);
        if (normal.squaredNorm() < 1e-24) normal = ui.unitOrthogonal();
        normal.normalize();
      }
      const double overlap = contact_range - distance;
      const Vec3 contact_point = 0.5 * (si + sj);
      const Vec3 arm_i = contact_point - xi;
      const Vec3 arm_j = contact_point - xj;
      const Vec3& wj = contact_angular_velocity_[j];
      const Vec3 v_rel = (contact_velocity_[i] + wi.cross(arm_i)) - (contact_velocity_[j] + wj.cross(arm_j));
      const Vec3 f = contact_force(law, normal, overlap, v_rel, dt, pair_spring_[k]);
      pair_force_[k] = f;
      pair_torque_i_[k] = arm_i.cross(f);
      pair_torque_j_[k] = -arm_j.cross(f);
      pair_touching_[k] = 1;
      max_overlap = std::max(max_overlap, overlap);
      ++contacts;
    }
  }

#pragma omp parallel for schedule(static) if (n > kParallelMinParticles)
  for (std::size_t i = 0; i < n; ++i) {
    p.force[i] = weight + external_force_[i];
    p.torque[i].setZero();
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = neighbors_.begin(i); k < neighbors_.begin(i + 1); ++k) {
      if (!pair_touching_[k]) continue;
      const int j = partners[k];
      p.force[i] += pair_force_[k];
      p.force[j] -= pair_force_[k];
      p.torque[i] += pair_torque_i_[k];
      p.torque[j] += pair_torque_j_[k];
    }
  }
  stats_.particle_contacts = contacts;
  stats_.max_overlap_m = max_overlap;
  add_wall_forces(p);
}

void DemSolver::add_wall_forces(ParticleState& p) {
  const std::size_t n = p.size();
  const Spherocylinder& shape = settings_.shape;
  const double half = 0.5 * shape.shaft_length_m;
  const double radius = shape.radius_m;
  const double dt = settings_.dt_s;
  const Vec3& box = settings_.box_m;
  const ContactCoefficients& law = law_.wall;
  // A sphere has one end point; counting it twice would double its wall force.
  const int ends = shape.shaft_length_m > 0.0 ? 2 : 1;
  double max_overlap = stats_.max_overlap_m;
  std::size_t contacts = 0;

#pragma omp parallel for schedule(static) if (n > kParallelMinParticles) reduction(max : max_overlap) reduction(+ : contacts)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = p.position[i];
    const Vec3& u = axes_[i];
    // Most particles are far from every wall: one box test skips the twelve end-wall checks.
    const Vec3 reach = ((half * u.cwiseAbs()).array() + radius).matrix();
    if ((x - reach).minCoeff() > 0.0 && ((box - x) - reach).minCoeff() > 0.0) {
      for (int slot = 0; slot < kWallSlotsPerParticle; ++slot) wall_spring_[i * kWallSlotsPerParticle + slot].setZero();
      continue;
    }
    const Vec3& w = contact_angular_velocity_[i];
    for (int e = 0; e < ends; ++e) {
      const Vec3 end = x + (e == 0 ? -half : half) * u;
      for (int wall = 0; wall < kWalls; ++wall) {
        const int axis = wall / 2;
        const bool upper = wall % 2 == 1;
        // Distance from the end point to the wall plane, positive inside the box.
        const double gap = upper ? box[axis] - end[axis] : end[axis];
        Vec3& spring = wall_spring_[i * kWallSlotsPerParticle + wall * 2 + e];
        if (gap >= radius) {
          spring.setZero();
          continue;
        }
        Vec3 normal = Vec3::Zero();  // from the particle towards the wall
        normal[axis] = upper ? 1.0 : -1.0;
        const double overlap = radius - gap;
        // Middle of the overlap zone, as for a pair.
        const Vec3 contact_point = end + (radius - 0.5 * overlap) * normal;
        const Vec3 arm = contact_point - x;
        const Vec3 v_rel = contact_velocity_[i] + w.cross(arm);
        const Vec3 f = contact_force(law, normal, overlap, v_rel, dt, spring);
        p.force[i] += f;
        p.torque[i] += arm.cross(f);
        max_overlap = std::max(max_overlap, overlap);
        ++contacts;
      }
    }
  }
  stats_.wall_contacts = contacts;
  stats_.max_overlap_m = max_overlap;
}

double DemSolver::contact_potential_energy(const ParticleState& p) const {
  const Spherocylinder& shape = settings_.shape;
  const double half = 0.5 * shape.shaft_length_m;
  const double contact_range = 2.0 * shape.radius_m;
  double energy = 0.0;
  const auto& partners = neighbors_.partners();
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t k = neighbors_.begin(i); k < neighbors_.begin(i + 1); ++k) {
      const int j = partners[k];
      const auto cp = segment_closest_points(p.position[i], p.axis(i), half, p.position[j], p.axis(j), half);
      const double overlap = contact_range - std::sqrt(cp.distance_squared);
      if (overlap > 0.0) energy += 0.5 * law_.particle.k_n * overlap * overlap;
      energy += 0.5 * law_.particle.k_t * pair_spring_[k].squaredNorm();
    }
  }
  const int ends = shape.shaft_length_m > 0.0 ? 2 : 1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int e = 0; e < ends; ++e) {
      const Vec3 end = p.position[i] + (e == 0 ? -half : half) * p.axis(i);
      for (int wall = 0; wall < kWalls; ++wall) {
        const int axis = wall / 2;
        const double gap = wall % 2 == 1 ? settings_.box_m[axis] - end[axis] : end[axis];
        if (gap < shape.radius_m) {
          const double overlap = shape.radius_m - gap;
          energy += 0.5 * law_.wall.k_n * overlap * overlap;
        }
        energy += 0.5 * law_.wall.k_t * wall_spring_[i * kWallSlotsPerParticle + wall * 2 + e].squaredNorm();
      }
    }
  }
  return energy;
}

// ---------------------------------------------------------------------------------------------
// Checkpoint state (persistent_state / restore_persistent_state). Kept together here, against
// the current internals (Verlet list + per-pair springs), so a change of the neighbour storage
// only has to rewrite this block.
// ---------------------------------------------------------------------------------------------

DemPersistentState DemSolver::persistent_state() const {
  DemPersistentState s;
  s.list_offsets = neighbors_.offsets();
  s.list_partners = neighbors_.partners();
  s.list_end_a_m = neighbors_.end_a_at_build();
  s.list_end_b_m = neighbors_.end_b_at_build();
  s.list_skin_m = neighbors_.skin();
  s.list_builds = neighbors_.builds();
  s.pair_spring_m = pair_spring_;
  s.wall_spring_m = wall_spring_;
  s.external_force_n = external_force_;
  s.stats = stats_;
  return s;
}

void DemSolver::restore_persistent_state(ParticleState& p, const DemPersistentState& s) {
  const std::size_t n = p.size();
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("DEM state: " + what);
  };
  require(s.list_offsets.size() == n + 1, "neighbour list offsets do not match the particle count");
  require(s.list_offsets.front() == 0 && std::is_sorted(s.list_offsets.begin(), s.list_offsets.end()) &&
              s.list_offsets.back() == s.list_partners.size(),
          "neighbour list offsets are not a valid CSR index");
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = s.list_offsets[i]; k < s.list_offsets[i + 1]; ++k) {
      const int j = s.list_partners[k];
      // The pair loop reads particle j unchecked and the spring merge needs ascending partners.
      require(j > static_cast<int>(i) && static_cast<std::size_t>(j) < n &&
                  (k == s.list_offsets[i] || s.list_partners[k - 1] < j),
              "neighbour list partner out of range or out of order");
    }
  }
  require(s.list_end_a_m.size() == n && s.list_end_b_m.size() == n, "rebuild reference has the wrong size");
  require(s.pair_spring_m.size() == s.list_partners.size(), "pair springs do not match the neighbour list");
  require(s.wall_spring_m.size() == n * kWallSlotsPerParticle, "wall springs do not match the particle count");
  require(s.external_force_n.size() == n, "external forces do not match the particle count");
  neighbors_.restore(s.list_offsets, s.list_partners, s.list_end_a_m, s.list_end_b_m, s.list_skin_m, s.list_builds);
  pair_spring_ = s.pair_spring_m;
  wall_spring_ = s.wall_spring_m;
  external_force_ = s.external_force_n;
  stats_ = s.stats;
  const std::size_t pairs = neighbors_.pair_count();
  pair_force_.resize(pairs);
  pair_torque_i_.resize(pairs);
  pair_torque_j_.resize(pairs);
  pair_touching_.resize(pairs);
  update_axes(p);
}

}  // namespace fluidbed
