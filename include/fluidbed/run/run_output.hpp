#pragma once
// Everything the run proper writes, as the time loop's observer: initial.h5, the time series,
// snapshots with profiles.h5 and run.xdmf (record/run_recorder), checkpoints, blowup.h5 when the
// run blows up, and the final files. Every file is written atomically.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "fluidbed/io/checkpoint.hpp"
#include "fluidbed/record/run_recorder.hpp"
#include "fluidbed/record/time_series.hpp"
#include "fluidbed/run/config.hpp"
#include "fluidbed/run/coupled_step.hpp"
#include "fluidbed/run/run_state.hpp"

namespace fluidbed {

class RunOutput {
 public:
  // last_step: the run's end. A fresh run writes initial.h5 now; a resumed one (resumed given)
  // takes its counters and rows from the checkpoint and its recorder back to the checkpoint's step.
  RunOutput(const Config& config, std::filesystem::path dir, RunState& state, const StepSettings& settings,
            std::int64_t last_step, const Checkpoint* resumed, std::ostream* log);

  // The time loop's observer (time_loop.hpp).
  bool after_step(std::int64_t step, double time_s);
  [[noreturn]] void blow_up(std::int64_t step, const std::string& problem);
  std::string progress_text() const;

  // SIGINT/SIGTERM: a checkpoint at this step and the time series so far.
  void interrupted(std::int64_t step);
  // final.h5, the recorder's files, the time series and the end checkpoint (so a finished run can
  // be extended with --resume and a later --end).
  void finish(std::int64_t step);
  const std::filesystem::path& last_checkpoint() const { return last_checkpoint_; }

 private:
  void save_checkpoint(std::int64_t step);
  SnapshotMetadata metadata(std::int64_t step) const;

  std::filesystem::path dir_;
  RunState& state_;
  std::string config_json_;
  double dt_s_;
  std::int64_t last_step_;
  std::int64_t snapshot_every_, series_every_, checkpoint_every_;
  std::int64_t snapshot_index_ = 0;
  std::int64_t last_checkpoint_step_ = -1;
  std::filesystem::path last_checkpoint_;
  TimeSeries series_;
  std::optional<RunRecorder> recorder_;
};

}  // namespace fluidbed
