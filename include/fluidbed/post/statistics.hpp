#pragma once
// Uncertainty of time averages over a chaotic bed: batch means with the batch length chosen from
// the integrated autocorrelation time, ratio (particle-weighted) averages, and the pooling of
// several runs of one case (bed seeds) into a case mean with a standard error that holds both the
// within-run and the seed-to-seed spread. How the choices were made: docs/analysis.md,
// "Uncertainty and comparisons".
#include <cstddef>
#include <limits>
#include <vector>

namespace fluidbed {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Integrated autocorrelation time tau = dt (1/2 + sum_{k>=1} rho(k)) of a uniformly sampled
// series, with Sokal's automatic window (the sum stops at the first lag M >= 5 tau(M)), in s.
// NaN for fewer than 8 samples or a constant series.
double integrated_autocorrelation_time(const std::vector<double>& samples, double dt_s);

// How a window is cut into batches.
struct BatchPlan {
  double batch_s = kNaN;                    // batch length, a whole number of granules
  std::size_t batches = 0;                  // whole batches in the window (a partial last one is dropped)
  double autocorrelation_time_s = kNaN;     // the tau the length was chosen from
  bool shorter_than_wanted = false;         // the batches are shorter than kBatchLengthInTau x tau
};

// Batches of at least kBatchLengthInTau autocorrelation times (so that batch means are nearly
// independent: their correlation is about tau / batch), rounded up to whole granules (the
// online profiles' time blocks), but never fewer than kMinimumBatches in the window: when both
// cannot hold, the batches are shortened to kMinimumBatches and shorter_than_wanted says so.
inline constexpr double kBatchLengthInTau = 5.0;
inline constexpr std::size_t kMinimumBatches = 4;
BatchPlan plan_batches(double autocorrelation_time_s, double window_s, double granule_s);

struct Estimate {
  double value = kNaN;           // the whole-window estimate
  double standard_error = kNaN;  // NaN with fewer than 2 batches
  std::size_t batches = 0;
};

// Mean of per-batch values (equal weights) and its standard error sd / sqrt(B).
Estimate mean_of_batches(const std::vector<double>& batch_values);

// Ratio average sum(numerator) / sum(denominator) from per-batch sums, with the batch-means
// standard error of a ratio estimator: sqrt(sum_b (n_b - R d_b)^2 / (B (B - 1))) / mean(d_b).
// This is the error of Eq. 15's particle-weighted mean (numerator: sum of v_z, denominator: the
// particle count) and, with the sample count as denominator, of a time average. Batches with
// d_b = 0 count (they hold no particle, which is part of the fluctuation); the error is unknown
// (NaN) unless at least two batches have d_b > 0.
Estimate ratio_of_batch_sums(const std::vector<double>& numerator, const std::vector<double>& denominator);

// The case mean of several runs (e.g. bed seeds) and its standard error:
// SE^2 = sum_i SE_i^2 / n^2 + s^2 / n, s^2 the seed-to-seed sample variance of the run values
// (0 for one run; the error is unknown when several runs were given but only one has a value).
// s^2 already holds part of the within-run noise, so this is conservative: it
// never claims a difference that either error alone would not allow.
struct CaseEstimate {
  double mean = kNaN;
  double within_run_standard_error = kNaN;  // sqrt(sum SE_i^2) / n
  double seed_spread = kNaN;                // s, sample standard deviation over the runs (NaN for one run)
  double standard_error = kNaN;             // combined, as above
  std::size_t runs = 0;                     // runs with a finite value
};
CaseEstimate pool_runs(const std::vector<Estimate>& runs);

// Whether two cases differ by more than twice their combined standard error
// sqrt(SE_a^2 + SE_b^2) (the project's criterion for a real difference).
struct Difference {
  double difference = kNaN;  // a - b
  double twice_combined_standard_error = kNaN;
  bool significant = false;  // false when either value or error is unknown
};
Difference compare_cases(const CaseEstimate& a, const CaseEstimate& b);

}  // namespace fluidbed
