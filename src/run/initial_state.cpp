#include "fluidbed/run/initial_state.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <ostream>
#include <sstream>

#include "fluidbed/core/interrupt.hpp"
#include "fluidbed/dem/deepest_overlap.hpp"
#include "fluidbed/dem/insertion.hpp"
#include "fluidbed/io/particle_csv.hpp"
#include "fluidbed/io/progress.hpp"
#include "fluidbed/io/snapshot.hpp"
#include "fluidbed/run/health.hpp"
#include "fluidbed/run/run_error.hpp"
#include "fluidbed/run/time_loop.hpp"

namespace fluidbed {

namespace {


std::string shape_text(const Spherocylinder& s) {
  std::ostringstream os;
  os << "R = " << s.radius_m << " m, L = " << s.shaft_length_m << " m, rho = " << s.density_kg_m3 << " kg/m3";
  return os.str();
}

void check_same_shape(const Spherocylinder& file_shape, const Spherocylinder& config_shape, const std::string& file) {
  auto differs = [](double a, double b) { return std::abs(a - b) > 1e-9 * std::max(std::abs(a), std::abs(b)); };
  if (differs(file_shape.radius_m, config_shape.radius_m) ||
      differs(file_shape.shaft_length_m, config_shape.shaft_length_m) ||
      differs(file_shape.density_kg_m3, config_shape.density_kg_m3)) {
    throw RunError(file + ": holds particles with " + shape_text(file_shape) + ", but particles.shape/density give " +
                   shape_text(config_shape));
  }
}

// A state read from a file must be physically usable: every shaft end inside the box.
void check_inside_box(const ParticleState& p, const Spherocylinder& shape, const Vec3& box, const std::string& source) {
  const double half = 0.5 * shape.shaft_length_m;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 u = p.axis(i);
    for (const Vec3& end : {Vec3(p.position[i] - half * u), Vec3(p.position[i] + half * u)}) {
      for (int a = 0; a < 3; ++a) {
        if (end[a] < 0.0 || end[a] > box[a]) {
          std::ostringstream os;
          os << source << ": particle " << p.id[i] << " at " << vec_text(p.position[i])
             << " m reaches outside the box [0, " << vec_text(box) << "] m";
          throw RunError(os.str());
        }
      }
    }
  }
}

// Hand-made or foreign states may have particles inside one another, which the springs would
// fire apart at absurd speeds.
void check_no_overlaps(const ParticleState& p, const Spherocylinder& shape, const Vec3& box, const std::string& source) {
  const auto deepest = deepest_pair_overlap(p, shape, box);
  if (!deepest || deepest->overlap_m <= kInputOverlapFraction * shape.width()) return;
  std::ostringstream os;
  os << source << ": particles " << p.id[deepest->i] << " and " << p.id[deepest->j] << " (at "
     << vec_text(p.position[deepest->i]) << " and " << vec_text(p.position[deepest->j]) << " m) overlap by "
     << deepest->overlap_m << " m, " << 100.0 * deepest->overlap_m / shape.width() << " % of the width (at most "
     << 100.0 * kInputOverlapFraction << " % allowed)";
  throw RunError(os.str());
}

// Kinetic energy is checked every 100 steps (1 ms at the paper dt): cheap and fine enough.
constexpr std::int64_t kSettleCheckEvery = 100;

// The time loop's observer while settling: stops once the bed is at rest.
class SettleObserver {
 public:
  SettleObserver(const RunState& state, const SettleConfig& settle) : state_(state), settle_(settle) {}

  bool after_step(std::int64_t step, double time_s) {
    if (step % kSettleCheckEvery != 0) return true;
    energy_J_ = translational_kinetic_energy(state_.particles, state_.shape) +
                rotational_kinetic_energy(state_.particles, state_.shape);
    if (time_s >= settle_.min_time_s && energy_J_ < settle_.kinetic_energy_J) return false;
    if (time_s >= settle_.max_time_s) {
      std::ostringstream os;
      os << "particles.initial.settle: the bed did not settle within max_time = " << settle_.max_time_s
         << " s (kinetic energy " << energy_J_ << " J, threshold " << settle_.kinetic_energy_J
         << " J); raise settle.max_time or settle.kinetic_energy";
      throw RunError(os.str());
    }
    return true;
  }
  [[noreturn]] void blow_up(std::int64_t, const std::string& problem) { throw BlowUpError("settling: " + problem); }
  std::string progress_text() const {
    std::ostringstream os;
    os << "kinetic energy " << std::scientific << std::setprecision(2) << energy_J_ << " J";
    return os.str();
  }

 private:
  const RunState& state_;
  const SettleConfig& settle_;
  double energy_J_ = 0.0;
};

// DEM steps until the kinetic energy is below settle.kinetic_energy and at least settle.min_time
// has passed; the settled bed, put at rest, becomes t = 0.
void settle(const Config& config, ParticleState& p, SettleReport& report, std::ostream* log, bool terminal) {
  const auto start = std::chrono::steady_clock::now();
  Config dem_only = config;
  dem_only.gas.enabled = false;
  dem_only.frozen_particles = false;
  RunState state(dem_only);
  state.start(std::move(p));
  const StepSettings settings = step_settings(dem_only);
  LoopPlan plan;
  plan.last_step = std::numeric_limits<std::int64_t>::max();  // the observer ends it
  plan.particle_check_every = kSettleCheckEvery;
  SettleObserver observer(state, config.initial.settle);
  std::optional<ProgressReporter> progress;
  if (log) progress.emplace(*log, "settling", 0.0, config.output.progress_interval_s, terminal);
  const LoopResult result = time_loop(state, dem_only, settings, plan, observer, progress ? &*progress : nullptr);
  if (result.end == LoopEnd::Interrupted) {
    throw InterruptedError(std::string("interrupted by ") + signal_name(result.signal) +
                               " while settling, before t = 0: no checkpoint (run again to start over)",
                           result.signal);
  }
  report.performed = true;
  report.steps = result.step;
  report.time_s = static_cast<double>(result.step) * settings.dt_s;
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (progress) progress->finish(report.time_s, report.steps, "settled, " + observer.progress_text());
  p = std::move(state.particles);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i].setZero();
    p.angular_momentum[i].setZero();
  }
}

}  // namespace

ParticleState prepare_initial_state(const Config& config, SettleReport& report, std::ostream* log, bool terminal) {
  ParticleState p;
  switch (config.initial.kind) {
    case InitialKind::Generate: {
      try {
        p = insert_random_particles(config.initial.generate, config.shape);
      } catch (const std::runtime_error& e) {
        throw RunError(e.what());
      }
      if (log) *log << "inserted " << p.size() << " particles\n";
      if (config.initial.settle.enabled) settle(config, p, report, log, terminal);
      break;
    }
    case InitialKind::Hdf5: {
      const std::string file = config.initial.file.string();
      Snapshot snap;
      try {
        snap = read_snapshot(config.initial.file);
      } catch (const std::runtime_error& e) {
        throw RunError(std::string("particles.initial.file: ") + e.what());
      }
      check_same_shape(snap.shape, config.shape, file);
      p = std::move(snap.particles);
      check_inside_box(p, config.shape, config.box_m, file);
      check_no_overlaps(p, config.shape, config.box_m, file);
      if (log) *log << "read " << p.size() << " particles from " << file << "\n";
      break;
    }
    case InitialKind::Csv: {
      const std::string file = config.initial.file.string();
      try {
        p = read_particle_csv(config.initial.file, config.shape);
      } catch (const std::runtime_error& e) {
        throw RunError(std::string("particles.initial.file: ") + e.what());
      }
      check_inside_box(p, config.shape, config.box_m, file);
      check_no_overlaps(p, config.shape, config.box_m, file);
      if (log) *log << "read " << p.size() << " particles from " << file << "\n";
      break;
    }
  }
  return p;
}

}  // namespace fluidbed
