#include "fluidbed/io/progress.hpp"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include <unistd.h>

namespace fluidbed {

ProgressReporter::ProgressReporter(std::ostream& out, std::string label, double end_time_s, double interval_s,
                                   bool terminal)
    : out_(out), label_(std::move(label)), end_time_s_(end_time_s), interval_s_(interval_s), terminal_(terminal),
      start_(std::chrono::steady_clock::now()), last_print_(start_) {}

bool ProgressReporter::stdout_is_terminal() { return ::isatty(STDOUT_FILENO) != 0; }

std::string ProgressReporter::format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  std::ostringstream os;
  if (s >= 3600) os << s / 3600 << "h" << std::setw(2) << std::setfill('0') << (s % 3600) / 60 << "m";
  else if (s >= 60) os << s / 60 << "m" << std::setw(2) << std::setfill('0') << s % 60 << "s";
  else os << s << "s";
  return os.str();
}

bool ProgressReporter::due(double time_s, std::int64_t step) {
  if (first_step_ < 0) {
    first_step_ = step;
    first_time_s_ = time_s;
  }
  if (++calls_ % 16 != 0) return false;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_print_).count() < interval_s_) return false;
  last_print_ = now;
  return true;
}

void ProgressReporter::finish(double time_s, std::int64_t step, const std::string& extra) {
  if (first_step_ < 0) {
    first_step_ = step;
    first_time_s_ = time_s;
  }
  print(time_s, step, extra, true);
}

void ProgressReporter::print(double time_s, std::int64_t step, const std::string& extra, bool final_line) {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = wall > 0 ? static_cast<double>(step - first_step_) / wall : 0.0;
  std::ostringstream os;
  os << label_ << ": t = " << std::fixed << std::setprecision(4) << time_s << " s";
  if (end_time_s_ > 0) {
    const double fraction = std::min(1.0, time_s / end_time_s_);
    os << " (" << std::setprecision(1) << 100.0 * fraction << " %)";
    const double done_s = time_s - first_time_s_;
    if (!final_line && done_s > 0) os << ", ETA " << format_duration(wall * (end_time_s_ - time_s) / done_s);
  }
  os << ", " << std::setprecision(0) << rate << " steps/s, wall " << format_duration(wall);
  if (!extra.empty()) os << ", " << extra;
  if (terminal_) {
    out_ << "\r\033[K" << os.str() << (final_line ? "\n" : "") << std::flush;
  } else {
    out_ << os.str() << "\n" << std::flush;
  }
}

}  // namespace fluidbed
