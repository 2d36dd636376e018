#include "fluidbed/post/statistics.hpp"

#include <algorithm>
#include <cmath>

namespace fluidbed {

double integrated_autocorrelation_time(const std::vector<double>& v, double dt_s) {
  const std::size_t n = v.size();
  if (n < 8 || !(dt_s > 0.0)) return kNaN;
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(n);
  double c0 = 0.0;
  for (double x : v) c0 += (x - mean) * (x - mean);
  if (!(c0 > 0.0)) return kNaN;
  // tau in samples: 1/2 + sum rho(k); the window M is the first lag with M >= 5 tau(M) (Sokal),
  // which keeps the noise of the far lags out while capturing the correlated part.
  double tau = 0.5;
  for (std::size_t k = 1; k < n / 2; ++k) {
    double ck = 0.0;
    for (std::size_t i = 0; i + k < n; ++i) ck += (v[i] - mean) * (v[i + k] - mean);
    tau += ck / c0;
    if (static_cast<double>(k) >= 5.0 * tau) break;
  }
  // A strongly periodic series can drive the sum below 1/2 (its negative lobes); an average over
  // it is then no worse than one of independent samples, so tau is at least one sample.
  return std::max(tau, 0.5) * dt_s;
}

BatchPlan plan_batches(double tau_s, double window_s, double granule_s) {
  BatchPlan p;
  p.autocorrelation_time_s = tau_s;
  if (!(window_s > 0.0) || !(granule_s > 0.0)) return p;
  const double total_granules = std::floor(window_s / granule_s + 1e-9);
  if (total_granules < 1.0) return p;
  double granules = 1.0;
  if (std::isfinite(tau_s) && tau_s > 0.0) granules = std::max(1.0, std::ceil(kBatchLengthInTau * tau_s / granule_s - 1e-9));
  const double most = std::floor(total_granules / static_cast<double>(kMinimumBatches));
  if (granules > most) {
    p.shorter_than_wanted = true;
    granules = std::max(1.0, most);
  }
  p.batch_s = granules * granule_s;
  p.batches = static_cast<std::size_t>(std::floor(total_granules / granules));
  return p;
}

Estimate mean_of_batches(const std::vector<double>& b) {
  Estimate e;
  std::vector<double> finite;
  for (double x : b) {
    if (std::isfinite(x)) finite.push_back(x);
  }
  e.batches = finite.size();
  if (finite.empty()) return e;
  double sum = 0.0;
  for (double x : finite) sum += x;
  e.value = sum / static_cast<double>(finite.size());
  if (finite.size() < 2) return e;
  double sq = 0.0;
  for (double x : finite) sq += (x - e.value) * (x - e.value);
  e.standard_error = std::sqrt(sq / static_cast<double>(finite.size() - 1) / static_cast<double>(finite.size()));
  return e;
}

Estimate ratio_of_batch_sums(const std::vector<double>& num, const std::vector<double>& den) {
  Estimate e;
  const std::size_t batches = std::min(num.size(), den.size());
  e.batches = batches;
  double sum_n = 0.0, sum_d = 0.0;
  for (std::size_t b = 0; b < batches; ++b) {
    sum_n += num[b];
    sum_d += den[b];
  }
  if (!(sum_d > 0.0)) return e;
  e.value = sum_n / sum_d;
  // With samples in one batch only, every residual below is zero: the spread between batches
  // is unknown, not zero (a rarely visited cell would otherwise claim an exact mean).
  const auto batches_with_samples = std::count_if(den.begin(), den.begin() + static_cast<std::ptrdiff_t>(batches),
                                                  [](double d) { return d > 0.0; });
  if (batches_with_samples < 2) return e;
  double sq = 0.0;
  for (std::size_t b = 0; b < batches; ++b) sq += (num[b] - e.value * den[b]) * (num[b] - e.value * den[b]);
  const double bd = static_cast<double>(batches);
  e.standard_error = std::sqrt(sq / (bd * (bd - 1.0))) / (sum_d / bd);
  return e;
}

CaseEstimate pool_runs(const std::vector<Estimate>& runs) {
  CaseEstimate c;
  std::vector<const Estimate*> finite;
  for (const auto& r : runs) {
    if (std::isfinite(r.value)) finite.push_back(&r);
  }
  c.runs = finite.size();
  if (finite.empty()) return c;
  const double n = static_cast<double>(finite.size());
  double sum = 0.0, sum_se2 = 0.0;
  bool errors_known = true;
  for (const Estimate* r : finite) {
    sum += r->value;
    sum_se2 += r->standard_error * r->standard_error;
    errors_known &= std::isfinite(r->standard_error);
  }
  c.mean = sum / n;
  if (errors_known) c.within_run_standard_error = std::sqrt(sum_se2) / n;
  double spread2 = 0.0;
  if (finite.size() >= 2) {
    for (const Estimate* r : finite) spread2 += (r->value - c.mean) * (r->value - c.mean);
    spread2 /= n - 1.0;
    c.seed_spread = std::sqrt(spread2);
  }
  // Several runs of which only one has a value (a cell only one seed's bed reached): the
  // seed-to-seed spread is unknown, so is the case's error.
  const bool spread_known = finite.size() >= 2 || runs.size() < 2;
  if (errors_known && spread_known) c.standard_error = std::sqrt(sum_se2 / (n * n) + spread2 / n);
  return c;
}

Difference compare_cases(const CaseEstimate& a, const CaseEstimate& b) {
  Difference d;
  d.difference = a.mean - b.mean;
  d.twice_combined_standard_error = 2.0 * std::sqrt(a.standard_error * a.standard_error + b.standard_error * b.standard_error);
  d.significant = std::isfinite(d.difference) && std::isfinite(d.twice_combined_standard_error) &&
                  std::abs(d.difference) > d.twice_combined_standard_error;
  return d;
}

}  // namespace fluidbed
