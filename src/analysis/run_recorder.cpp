#include "fluidbed/analysis/run_recorder.hpp"

#include <cmath>

#include "fluidbed/cfd/gas_solver.hpp"

namespace fluidbed {

RunRecorder::RunRecorder(const Config& config, std::filesystem::path run_dir, double outer_dt_s,
                         const std::filesystem::path& initial_file)
    : dir_(std::move(run_dir)) {
  if (config.analysis.enabled && config.gas.enabled && config.has_particles) {
    const auto& c = config.gas.cells;
    const MacGrid grid(c[0], c[1], c[2], config.box_m);
    const double interval = config.analysis.sample_interval_s > 0.0 ? config.analysis.sample_interval_s : outer_dt_s;
    sample_every_ = std::max<std::int64_t>(1, std::llround(interval / outer_dt_s));
    profiles_.emplace(ProfileLayout::make(grid, config.analysis), config.analysis.block_s,
                      static_cast<double>(sample_every_) * outer_dt_s);
  }
  frames_.push_back(describe_snapshot(initial_file, dir_));
  write_files();
}

void RunRecorder::after_step(std::int64_t step, double time_s, const ParticleState* particles, const GasSolver* gas) {
  if (!profiles_ || !particles || !gas || step % sample_every_ != 0) return;
  profiles_->add_sample(*particles, &gas->void_fraction(), time_s);
}

void RunRecorder::snapshot_written(const std::filesystem::path& file) {
  frames_.push_back(describe_snapshot(file, dir_));
  write_files();
}

void RunRecorder::finish(const std::filesystem::path& final_file) {
  XdmfFrame last = describe_snapshot(final_file, dir_);
  // final.h5 repeats the last snapshot when the end falls on a snapshot time; one frame per time.
  if (last.step > frames_.back().step) frames_.push_back(std::move(last));
  write_files();
}

void RunRecorder::write_files() {
  write_xdmf(dir_ / kRunXdmfName, frames_);
  if (profiles_) profiles_->write(dir_ / kProfilesFileName);
}

}  // namespace fluidbed
