#pragma once
// Runs of one case (the same physics, other bed seeds) pooled into case means with a standard
// error that holds the within-run and the seed-to-seed spread (post/statistics.hpp), and every
// case compared with the first (the reference) by the project's criterion: a difference is real
// only when it exceeds twice the combined standard error.
#include <iosfwd>
#include <string>
#include <vector>

#include "fluidbed/post/run_analysis.hpp"
#include "fluidbed/post/statistics.hpp"

namespace fluidbed {

struct CaseAnalysis {
  std::string name;
  std::vector<const RunAnalysis*> runs;
  ProfileLayout layout;
  std::vector<CaseEstimate> v_z_m_s, eps_f, uz2_minus_third;  // per profile slot
  std::vector<std::pair<DiagnosticValue, CaseEstimate>> diagnostics;  // per scalar diagnostic (unit, name)
  CaseEstimate half_solids_height_m;
};

// Whether a run label or case name can be a CSV cell and column name as the analysis writes them
// (unquoted): no commas, quotes or line breaks.
bool is_csv_safe_name(const std::string& name);

// Cases in the order their first run appears. The runs must share the profile layout.
std::vector<CaseAnalysis> pool_cases(const std::vector<RunAnalysis>& runs);

// cases_profiles.csv: the columns of profiles.csv (run = case name; values: case means; *_se: the
// combined error) and, per quantity, the seed spread and the number of runs.
std::string cases_profiles_csv(const std::vector<CaseAnalysis>& cases);
// cases_regime.csv: case,quantity,unit,mean,standard_error,within_run_se,seed_spread,runs
std::string cases_regime_csv(const std::vector<CaseAnalysis>& cases);
// comparison.csv: every pair of cases (those against the first case first, then against the
// second, ...), per quantity, height and x cell, and per scalar diagnostic: case,reference,
// quantity,height_m,x_over_width,case_mean,reference_mean,difference,twice_combined_se,significant
std::string comparison_csv(const std::vector<CaseAnalysis>& cases);
// A short table a person can read: per quantity and height, how many x cells differ and where.
void print_comparison(std::ostream& os, const std::vector<CaseAnalysis>& cases);

}  // namespace fluidbed
