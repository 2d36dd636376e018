#pragma once
// Progress on the terminal: simulated time, % done, steps/s and ETA, redrawn in place on a
// terminal and printed as one plain line per interval otherwise (logs, CI, pipes).
#include <chrono>
#include <cstdint>
#include <ostream>
#include <string>

namespace fluidbed {

class ProgressReporter {
 public:
  ProgressReporter(std::ostream& out, std::string label, double end_time_s, double interval_s, bool terminal);
  // Cheap when nothing is due: only reads the clock every few calls.
  void update(double time_s, std::int64_t step, const std::string& extra = "") {
    if (due(time_s, step)) show(time_s, step, extra);
  }
  // The same in two parts, for callers whose extra text costs something to build: whether a line
  // is due now, and the line. The first call marks where this reporter's run began (a resumed run
  // begins at its checkpoint's time: its ETA counts only the simulated time it has done itself).
  bool due(double time_s, std::int64_t step);
  void show(double time_s, std::int64_t step, const std::string& extra) { print(time_s, step, extra, false); }
  void finish(double time_s, std::int64_t step, const std::string& extra = "");

  static bool stdout_is_terminal();
  static std::string format_duration(double seconds);

 private:
  void print(double time_s, std::int64_t step, const std::string& extra, bool final_line);

  std::ostream& out_;
  std::string label_;
  double end_time_s_;
  double interval_s_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_print_;
  std::int64_t first_step_ = -1;
  double first_time_s_ = 0.0;
  std::int64_t calls_ = 0;
};

}  // namespace fluidbed
