#include "fluidbed/run/simulation.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <optional>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <omp.h>

#include "fluidbed/record/run_recorder.hpp"
#include "fluidbed/cfd/gas_solver.hpp"
#include "fluidbed/coupling/fluid_particle_coupling.hpp"
#include "fluidbed/dem/insertion.hpp"
#include "fluidbed/core/interrupt.hpp"
#include "fluidbed/io/atomic_file.hpp"
#include "fluidbed/io/checkpoint.hpp"
#include "fluidbed/io/particle_csv.hpp"
#include "fluidbed/io/progress.hpp"
#include "fluidbed/io/snapshot.hpp"
#include "fluidbed/run/health.hpp"
#include "fluidbed/run/resume.hpp"

namespace fluidbed {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string vec_text(const Vec3& v) {
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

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

void settle(const Config& config, DemSolver& dem, ParticleState& p, SettleReport& report, std::ostream* log,
            bool terminal) {
  const SettleConfig& s = config.initial.settle;
  const auto start = Clock::now();
  const double dt = config.dem.dt_s;
  std::int64_t step = 0;
  double t = 0.0, energy = 0.0;
  std::optional<ProgressReporter> progress;
  if (log) progress.emplace(*log, "settling", 0.0, config.output.progress_interval_s, terminal);
  dem.initialize(p);
  // Kinetic energy is checked every 100 steps (1 ms at the paper dt): cheap and fine enough.
  const std::int64_t check_every = 100;
  for (;;) {
    dem.step(p);
    ++step;
    t = static_cast<double>(step) * dt;
    if (step % check_every != 0) continue;
    energy = translational_kinetic_energy(p, config.shape) + rotational_kinetic_energy(p, config.shape);
    if (const int signal = interrupt_signal()) {
      throw InterruptedError(std::string("interrupted by ") + signal_name(signal) +
                                 " while settling, before t = 0: no checkpoint (run again to start over)",
                             signal);
    }
    if (auto problem = check_particles(p, dem.contact_stats(), config, t)) throw BlowUpError("settling: " + *problem);
    if (t >= s.min_time_s && energy < s.kinetic_energy_J) break;
    if (t >= s.max_time_s) {
      std::ostringstream os;
      os << "particles.initial.settle: the bed did not settle within max_time = " << s.max_time_s
         << " s (kinetic energy " << energy << " J, threshold " << s.kinetic_energy_J
         << " J); raise settle.max_time or settle.kinetic_energy";
      throw RunError(os.str());
    }
    if (progress) {
      std::ostringstream extra;
      extra << "kinetic energy " << std::scientific << std::setprecision(2) << energy << " J";
      progress->update(t, step, extra.str());
    }
  }
  report.performed = true;
  report.time_s = t;
  report.steps = step;
  report.wall_time_s = seconds_since(start);
  if (progress) {
    std::ostringstream extra;
    extra << "settled, kinetic energy " << std::scientific << std::setprecision(2) << energy << " J";
    progress->finish(t, step, extra.str());
  }
  // The settled bed is the run's t = 0: at rest means at rest.
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i].setZero();
    p.angular_momentum[i].setZero();
  }
}

}  // namespace

ParticleState prepare_initial_state(const Config& config, DemSolver& dem, SettleReport& report, std::ostream* log,
                                    bool terminal) {
  ParticleState p;
  switch (config.initial.kind) {
    case InitialKind::Generate: {
      try {
        p = insert_random_particles(config.initial.generate, config.shape);
      } catch (const std::runtime_error& e) {
        throw RunError(e.what());
      }
      if (log) *log << "inserted " << p.size() << " particles\n";
      if (config.initial.settle.enabled) settle(config, dem, p, report, log, terminal);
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

namespace {

// One row per output.timeseries_interval; the whole table is rewritten atomically with each
// snapshot, so the file on disk is always complete.
class TimeSeries {
 public:
  explicit TimeSeries(bool gas) : gas_(gas) {}
  void add(double t, const ParticleState* p, const Spherocylinder& shape, const DemSolver* dem,
           const GasStepDiagnostics* d, double gas_kinetic_energy, double inlet_velocity) {
    std::ostringstream row;
    row.precision(9);
    row << t;
    if (p) {
      row << "," << bed_height(*p, shape) << ","
          << translational_kinetic_energy(*p, shape) + rotational_kinetic_energy(*p, shape) << ","
          << (dem ? dem->contact_stats().max_overlap_m : 0.0);
    } else {
      row << ",,,";
    }
    if (gas_ && d) {
      row << "," << inlet_velocity << "," << d->pressure_drop_pa << "," << d->mass_imbalance_max << "," << d->mass_imbalance_global << ","
          << d->clamped_cells << "," << d->pressure_iterations << "," << d->cfl << "," << gas_kinetic_energy;
    }
    rows_ += row.str() + "\n";
  }
  void write(const std::filesystem::path& file) const {
    std::string header = "time_s,bed_height_m,particle_kinetic_energy_J,max_overlap_m";
    if (gas_) {
      header += ",inlet_velocity_m_s,pressure_drop_pa,mass_imbalance_max,mass_imbalance_global,clamped_cells,pressure_iterations,cfl,"
                "gas_kinetic_energy_J";
    }
    write_text_file_atomically(file, header + "\n" + rows_);
  }
  // The rows so far, for checkpoints (a resumed run rewrites the file from them).
  const std::string& rows() const { return rows_; }
  void restore(std::string rows) { rows_ = std::move(rows); }

 private:
  bool gas_;
  std::string rows_;
};

double gas_kinetic_energy(const GasSolver& gas, CellVectorField& scratch) {
  gas.cell_velocity(scratch);
  const auto& eps = gas.void_fraction();
  double sum = 0.0;
  for (std::size_t c = 0; c < scratch.size(); ++c) {
    sum += eps[c] * (scratch.x[c] * scratch.x[c] + scratch.y[c] * scratch.y[c] + scratch.z[c] * scratch.z[c]);
  }
  return 0.5 * gas.config().density_kg_m3 * gas.grid().cell_volume_m3() * sum;
}

// A checkpoint to resume from: readable and of this config.
Checkpoint open_checkpoint(const Config& config, const std::filesystem::path& file, std::ostream* log) {
  Checkpoint c;
  try {
    c = read_checkpoint(file);
  } catch (const std::runtime_error& e) {
    throw RunError(std::string("cannot resume: ") + e.what());
  }
  check_resume_config(config.source, c.config_json, file.string());
  if (log) {
    *log << "resuming from " << file.string() << " at t = " << c.time_s << " s (step " << c.step << ")\n";
    if (c.threads != omp_get_max_threads()) {
      *log << "note: the checkpoint was written with " << c.threads << " thread(s), this run uses "
           << omp_get_max_threads() << ": the continuation is not bit-identical to the uninterrupted run\n";
    }
  }
  return c;
}

void check_resume_end(const Checkpoint& c, const std::string& file, std::int64_t steps, double end_time_s) {
  if (c.step <= steps) return;
  std::ostringstream os;
  os << "cannot resume: " << file << " is at t = " << c.time_s << " s, past time.end = " << end_time_s
     << " s (give a later --end)";
  throw RunError(os.str());
}

}  // namespace

RunSummary run_simulation(const Config& config, const RunOptions& options) {
  RunSummary summary;
  summary.output_dir = options.output_dir ? *options.output_dir : config.output.dir;
  const auto& dir = summary.output_dir;
  std::error_code error;
  std::filesystem::create_directories(dir / "snapshots", error);
  if (error) throw RunError("output folder " + dir.string() + ": cannot create (" + error.message() + ")");
  // Leftovers of a run killed while writing: never read, but they would pile up.
  remove_stale_temporaries(dir);
  remove_stale_temporaries(dir / "snapshots");
  std::ostream* log = options.log;
  const std::string config_json = config.source.dump(2);
  try {
    write_text_file_atomically(dir / "config.json", config_json + "\n");
  } catch (const std::runtime_error& e) {
    throw RunError(std::string("output folder ") + dir.string() + " is not writable: " + e.what());
  }
  // From here on SIGINT/SIGTERM ask for a checkpoint and a clean stop.
  std::optional<InterruptHandlers> interrupts;
  if (options.catch_signals) interrupts.emplace();
  if (log) {
    if (const auto warning = dem_time_step_warning(config)) *log << "warning: " << *warning << "\n";
  }

  // A resumed run takes its state from the checkpoint instead of preparing one.
  std::optional<Checkpoint> resumed;
  if (options.resume_from) resumed = open_checkpoint(config, *options.resume_from, log);

  // State: particles (unless gas-only), the gas (if enabled), and what couples them.
  const bool with_particles = config.has_particles;
  const bool with_gas = config.gas.enabled;
  DemSolver dem(dem_settings(config));
  ParticleState particles;
  if (with_particles && !resumed) {
    particles = prepare_initial_state(config, dem, summary.settle, log, options.terminal);
    dem.initialize(particles);
  }
  std::optional<GasSolver> gas;
  std::optional<FluidParticleCoupling> coupling;
  if (with_gas) {
    gas.emplace(config.gas, config.box_m, config.gravity_m_s2);
    if (with_particles) {
      coupling.emplace(config.coupling, config.shape,
                       closures::FluidProperties{config.gas.density_kg_m3, config.gas.viscosity_pa_s}, gas->grid());
      if (!resumed) gas->initialise_void_fraction(coupling->update_void_fraction(particles));
    } else if (!resumed) {
      gas->initialise_void_fraction(std::vector<double>(gas->grid().cell_count(), 1.0));
    }
  }
  if (resumed) {
    restore_checkpoint(*resumed, options.resume_from->string(), with_particles ? &particles : nullptr,
                       with_particles ? &dem : nullptr, gas ? &*gas : nullptr);
  }
  std::vector<Vec3>* hydrodynamic_force = coupling ? &dem.external_force() : nullptr;
  auto content = [&]() {
    return SnapshotContent{with_particles ? &particles : nullptr, &config.shape, hydrodynamic_force,
                           gas ? &*gas : nullptr};
  };

  // The outer step is the CFD step when there is gas (with its DEM substeps), else the DEM step.
  const int substeps = config.coupling.dem_steps_per_cfd_step;
  const double dt = with_gas ? config.gas.dt_s : config.dem.dt_s;
  const auto steps = static_cast<std::int64_t>(std::llround(config.end_time_s / dt));
  auto every = [&](double interval) {
    return interval > 0 ? std::max<std::int64_t>(1, std::llround(interval / dt)) : std::int64_t{0};
  };
  const std::int64_t snapshot_every = every(config.output.snapshot_interval_s);
  const std::int64_t series_every = every(config.output.timeseries_interval_s);
  const std::int64_t checkpoint_every = every(config.output.checkpoint_interval_s);

  TimeSeries series(with_gas);
  std::int64_t snapshot_index = 0, first_step = 0;
  if (resumed) {
    check_resume_end(*resumed, options.resume_from->string(), steps, config.end_time_s);
    first_step = resumed->step;
    snapshot_index = resumed->snapshot_index;
    summary.pressure_iterations = resumed->pressure_iterations;
    summary.resumed_from_step = first_step;
    series.restore(std::move(resumed->timeseries_rows));
    resumed.reset();  // the state lives in the solvers now
  } else {
    write_snapshot(dir / "initial.h5", content(), SnapshotMetadata{0.0, 0, config_json});
  }
  std::optional<MacGrid> profile_grid;
  if (config.analysis.enabled && gas && with_particles) profile_grid = gas->grid();
  RunRecorder recorder(config.analysis, profile_grid, dir, dt, dir / "initial.h5");  // profiles.h5 and run.xdmf
  if (first_step > 0) {
    const std::string note = recorder.resume_from(first_step, static_cast<double>(first_step) * dt);
    if (log && !note.empty()) *log << note << "\n";
  }
  if (log && summary.settle.performed) {
    const BedMetrics bed = bed_metrics(particles, config.shape, config.box_m);
    *log << "settled bed: height " << bed.height_m << " m, solid fraction " << bed.solid_fraction
         << ", deepest overlap " << dem.contact_stats().max_overlap_m / config.shape.width() * 100.0
         << " % of the width, " << summary.settle.steps << " DEM steps in " << summary.settle.wall_time_s << " s ("
         << static_cast<double>(summary.settle.steps) / summary.settle.wall_time_s << " steps/s)\n";
  }

  GasStepDiagnostics diagnostics;
  CellVectorField scratch;
  std::optional<ProgressReporter> progress;
  if (log && steps > first_step) {
    progress.emplace(*log, "run", config.end_time_s, config.output.progress_interval_s, options.terminal);
  }
  const auto start = Clock::now();
  const double dem_busy_at_start = dem.busy_seconds();  // settling is not part of the run
  const double coupling_busy_at_start = coupling ? coupling->busy_seconds() : 0.0;  // nor the first eps_f
  const std::int64_t dem_steps_at_start = dem.steps_taken();
  // One outer step: MODEL.md section 4, a line per stage.
  auto advance = [&](std::int64_t step) {
    if (!gas) {
      if (!config.frozen_particles) dem.step(particles);
      return;
    }
    if (config.gas.inlet_ramp_time_s > 0.0) {
      const double ramp = std::min(1.0, static_cast<double>(step) * dt / config.gas.inlet_ramp_time_s);
      gas->set_inlet_velocity(ramp * config.gas.inlet_velocity_m_s);
    }
    if (coupling) {
      gas->set_void_fraction(coupling->update_void_fraction(particles));  // eps_f from the particles
      coupling->prepare_exchange(particles, *gas);                         // closures at the gas state
      gas->set_particle_coupling(coupling->beta(), coupling->particle_velocity(), coupling->source());
    }
    diagnostics = gas->step(config.gas.dt_s);  // PISO with the implicit drag
    summary.pressure_iterations += diagnostics.pressure_iterations;
    if (!coupling) return;
    coupling->compute_particle_forces(particles, *gas, dem.external_force());  // held over the substeps
    if (config.frozen_particles) return;
    for (int sub = 0; sub < substeps; ++sub) dem.step(particles);
  };

  // Numerical health after an outer step. The particle check is one pass over the particles:
  // every CFD step (before the coupling reads the positions), every 10 steps in DEM-only runs.
  const std::int64_t particle_check_every = with_gas ? 1 : 10;
  auto health = [&](std::int64_t step, double t) -> std::optional<std::string> {
    if (gas) {
      if (auto problem = check_gas(*gas, diagnostics, config, t)) return problem;
    }
    if (with_particles && (step % particle_check_every == 0 || step == steps)) {
      return check_particles(particles, dem.contact_stats(), config, t);
    }
    return std::nullopt;
  };
  // The state that blew up goes to blowup.h5 for inspection; the run stops.
  auto blow_up = [&](std::int64_t step, const std::string& message) {
    write_snapshot(dir / kBlowUpSnapshotName, content(),
                   SnapshotMetadata{static_cast<double>(step) * dt, step, config_json});
    series.write(dir / "timeseries.csv");
    throw BlowUpError(message + "; the last state is in " + (dir / kBlowUpSnapshotName).string());
  };
  auto save_checkpoint = [&](std::int64_t step) {
    Checkpoint c = capture_checkpoint(with_particles ? &particles : nullptr, with_particles ? &dem : nullptr,
                                      gas ? &*gas : nullptr);
    c.config_json = config_json;
    c.step = step;
    c.time_s = static_cast<double>(step) * dt;
    c.snapshot_index = snapshot_index;
    c.pressure_iterations = summary.pressure_iterations;
    c.timeseries_rows = series.rows();
    summary.checkpoint = dir / kCheckpointFileName;
    write_checkpoint(summary.checkpoint, c);
    recorder.checkpoint_written();
  };

  for (std::int64_t step = first_step + 1; step <= steps; ++step) {
    const double t = static_cast<double>(step) * dt;
    try {
      advance(step);
    } catch (const GasSolverError& e) {
      blow_up(step, explain_gas_failure(*gas, e.what(), config, t));
    }
    if (const auto problem = health(step, t)) blow_up(step, *problem);
    recorder.after_step(step, t, with_particles ? &particles : nullptr, gas ? &*gas : nullptr);
    if (series_every > 0 && step % series_every == 0) {
      series.add(t, with_particles ? &particles : nullptr, config.shape, with_particles ? &dem : nullptr,
                 gas ? &diagnostics : nullptr, gas ? gas_kinetic_energy(*gas, scratch) : 0.0,
                 gas ? gas->inlet_velocity() : 0.0);
    }
    if (snapshot_every > 0 && step % snapshot_every == 0) {
      char name[40];
      std::snprintf(name, sizeof name, "snapshot_%06lld.h5", static_cast<long long>(++snapshot_index));
      write_snapshot(dir / "snapshots" / name, content(), SnapshotMetadata{t, step, config_json});
      recorder.snapshot_written(dir / "snapshots" / name);
      series.write(dir / "timeseries.csv");
    }
    const int signal = interrupt_signal();
    if (signal || (checkpoint_every > 0 && step % checkpoint_every == 0 && step < steps)) save_checkpoint(step);
    if (signal) {
      series.write(dir / "timeseries.csv");
      if (progress) progress->finish(t, step, std::string("interrupted by ") + signal_name(signal));
      summary.interrupted_by = signal;
      summary.steps = step;
      summary.simulated_time_s = t;
      summary.wall_time_s = seconds_since(start);
      return summary;
    }
    if (progress) {
      std::string extra;
      if (gas) {
        std::ostringstream os;
        os << std::setprecision(4) << "dp " << diagnostics.pressure_drop_pa << " Pa, CFL " << diagnostics.cfl;
        extra = os.str();
      }
      progress->update(t, step, extra);
    }
  }
  summary.steps = steps;
  summary.simulated_time_s = static_cast<double>(steps) * dt;
  summary.wall_time_s = seconds_since(start);
  summary.dem_wall_time_s = dem.busy_seconds() - dem_busy_at_start;
  summary.dem_steps = dem.steps_taken() - dem_steps_at_start;
  summary.gas_wall_time_s = gas ? gas->busy_seconds() : 0.0;
  summary.coupling_wall_time_s = coupling ? coupling->busy_seconds() - coupling_busy_at_start : 0.0;
  summary.threads = omp_get_max_threads();
  summary.particles = particles.size();
  if (progress) progress->finish(summary.simulated_time_s, steps);
  write_snapshot(dir / "final.h5", content(), SnapshotMetadata{summary.simulated_time_s, steps, config_json});
  recorder.finish(dir / "final.h5");
  series.write(dir / "timeseries.csv");
  // The end is a checkpoint too, so a finished run can be extended (--resume with a later --end).
  save_checkpoint(steps);
  if (with_particles) {
    summary.max_overlap_m = dem.contact_stats().max_overlap_m;
    summary.neighbor_builds = dem.neighbor_list().builds();
    summary.bed = bed_metrics(particles, config.shape, config.box_m);
  }
  summary.last_gas_step = diagnostics;
  summary.peak_memory_bytes = peak_resident_memory_bytes();
  write_text_file_atomically(dir / "summary.json", summary_json(summary, config) + "\n");
  return summary;
}

std::int64_t peak_resident_memory_bytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return 1024 * std::stoll(line.substr(6));  // the kernel reports kB
  }
  return 0;
}

std::string summary_json(const RunSummary& s, const Config& config) {
  const double other = s.wall_time_s - s.dem_wall_time_s - s.gas_wall_time_s - s.coupling_wall_time_s;
  nlohmann::json j = {
      {"simulated_time_s", s.simulated_time_s},
      {"steps", s.steps},
      {"dem_steps", s.dem_steps},
      {"particles", s.particles},
      {"gas_cells", config.gas.enabled ? config.gas.cells[0] * config.gas.cells[1] * config.gas.cells[2] : 0},
      {"threads", s.threads},
      {"wall_time_s", s.wall_time_s},
      {"wall_time_per_simulated_second_s", s.simulated_time_s > 0 ? s.wall_time_s / s.simulated_time_s : 0.0},
      {"stage_wall_time_s", {{"dem", s.dem_wall_time_s}, {"gas", s.gas_wall_time_s}, {"coupling", s.coupling_wall_time_s},
                             {"output_and_other", other}}},
      {"settle", {{"performed", s.settle.performed}, {"simulated_time_s", s.settle.time_s}, {"steps", s.settle.steps},
                  {"wall_time_s", s.settle.wall_time_s}}},
      {"neighbor_builds", s.neighbor_builds},
      {"pressure_iterations", s.pressure_iterations},
      {"max_overlap_m", s.max_overlap_m},
      {"bed_height_m", s.bed.height_m},
      {"peak_memory_bytes", s.peak_memory_bytes},
  };
  return j.dump(2);
}

}  // namespace fluidbed
