#include "fluidbed/post/case_comparison.hpp"

#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace fluidbed {

bool is_csv_safe_name(const std::string& name) { return name.find_first_of(",\"\n\r") == std::string::npos; }

namespace {

struct ProfileQuantity {
  const char* name;
  std::vector<double> ProfileAverages::*value;
  std::vector<double> ProfileAverages::*error;
  std::vector<CaseEstimate> CaseAnalysis::*pooled;
};

const ProfileQuantity kProfileQuantities[] = {
    {"v_z_m_s", &ProfileAverages::v_z_m_s, &ProfileAverages::v_z_se_m_s, &CaseAnalysis::v_z_m_s},
    {"eps_f", &ProfileAverages::eps_f, &ProfileAverages::eps_f_se, &CaseAnalysis::eps_f},
    {"uz2_minus_third", &ProfileAverages::uz2_minus_third, &ProfileAverages::uz2_se, &CaseAnalysis::uz2_minus_third},
};

void put(std::ostream& os, double v) {
  if (std::isfinite(v)) os << v;
  else os << "nan";
}

const DiagnosticValue* find_diagnostic(const std::vector<DiagnosticValue>& values, const std::string& quantity) {
  for (const auto& v : values) {
    if (v.quantity == quantity) return &v;
  }
  return nullptr;
}

// The reference case's estimate of a quantity; unknown when it has none (then nothing differs).
CaseEstimate reference_estimate(const CaseAnalysis& ref, const std::string& quantity) {
  for (const auto& [d, e] : ref.diagnostics) {
    if (d.quantity == quantity) return e;
  }
  return CaseEstimate{};
}

}  // namespace

std::vector<CaseAnalysis> pool_cases(const std::vector<RunAnalysis>& runs) {
  std::vector<CaseAnalysis> cases;
  for (const auto& r : runs) {
    CaseAnalysis* c = nullptr;
    for (auto& existing : cases) {
      if (existing.name == r.case_name) c = &existing;
    }
    if (!c) {
      cases.push_back(CaseAnalysis{});
      c = &cases.back();
      c->name = r.case_name;
      c->layout = r.profiles.layout;
    }
    if (!c->layout.same_cells(r.profiles.layout)) {
      throw std::runtime_error("case " + c->name + ": run " + r.label + " has other profile cells than its first run");
    }
    c->runs.push_back(&r);
  }
  for (auto& c : cases) {
    const std::size_t slots = c.layout.slots();
    for (const auto& q : kProfileQuantities) {
      auto& pooled = c.*q.pooled;
      pooled.resize(slots);
      for (std::size_t s = 0; s < slots; ++s) {
        std::vector<Estimate> per_run;
        for (const RunAnalysis* r : c.runs) {
          const auto& errors = r->profiles.*q.error;
          per_run.push_back(Estimate{(r->profiles.*q.value)[s], errors.empty() ? kNaN : errors[s], r->profiles.batches});
        }
        pooled[s] = pool_runs(per_run);
      }
    }
    // Every quantity any run of the case has (a kept run without snapshots lacks some), each run
    // that lacks it counted as unknown, so one seed's value alone gets no error.
    std::vector<std::vector<DiagnosticValue>> values_of_run;
    std::vector<DiagnosticValue> names;
    for (const RunAnalysis* r : c.runs) {
      values_of_run.push_back(diagnostic_values(r->bed));
      for (const auto& d : values_of_run.back()) {
        if (!find_diagnostic(names, d.quantity)) names.push_back(d);
      }
    }
    for (const auto& name : names) {
      std::vector<Estimate> per_run;
      for (const auto& values : values_of_run) {
        const DiagnosticValue* d = find_diagnostic(values, name.quantity);
        per_run.push_back(d ? d->estimate : Estimate{});
      }
      c.diagnostics.emplace_back(name, pool_runs(per_run));
    }
    std::vector<Estimate> half;
    for (const RunAnalysis* r : c.runs) half.push_back(r->axial.half_height_m);
    c.half_solids_height_m = pool_runs(half);
  }
  return cases;
}

std::string cases_profiles_csv(const std::vector<CaseAnalysis>& cases) {
  std::ostringstream os;
  os << std::setprecision(10)
     << "run,height_m,layer,x_index,x_m,x_over_width,v_z_m_s,eps_f,uz2_minus_third,v_z_se_m_s,eps_f_se,uz2_se,"
        "v_z_seed_spread_m_s,eps_f_seed_spread,uz2_seed_spread,runs\n";
  for (const auto& c : cases) {
    const MacGrid& g = c.layout.grid;
    for (std::size_t h = 0; h < c.layout.heights_m.size(); ++h) {
      for (int i = 0; i < g.nx; ++i) {
        const std::size_t s = h * static_cast<std::size_t>(g.nx) + static_cast<std::size_t>(i);
        const double x = (i + 0.5) * g.dx_m;
        os << c.name << "," << c.layout.heights_m[h] << "," << c.layout.layers[h] << "," << i << "," << x << ","
           << x / g.lx_m;
        for (const auto& q : kProfileQuantities) os << ",", put(os, (c.*q.pooled)[s].mean);
        for (const auto& q : kProfileQuantities) os << ",", put(os, (c.*q.pooled)[s].standard_error);
        for (const auto& q : kProfileQuantities) os << ",", put(os, (c.*q.pooled)[s].seed_spread);
        os << "," << c.runs.size() << "\n";
      }
    }
  }
  return os.str();
}

std::string cases_regime_csv(const std::vector<CaseAnalysis>& cases) {
  std::ostringstream os;
  os << std::setprecision(8) << "case,quantity,unit,mean,standard_error,within_run_se,seed_spread,runs\n";
  auto row = [&](const std::string& c, const std::string& q, const std::string& unit, const CaseEstimate& e) {
    os << c << "," << q << "," << unit << ",";
    put(os, e.mean);
    os << ",";
    put(os, e.standard_error);
    os << ",";
    put(os, e.within_run_standard_error);
    os << ",";
    put(os, e.seed_spread);
    os << "," << e.runs << "\n";
  };
  for (const auto& c : cases) {
    for (const auto& [d, e] : c.diagnostics) row(c.name, d.quantity, d.unit, e);
    row(c.name, "half_solids_height", "m", c.half_solids_height_m);
  }
  return os.str();
}

std::string comparison_csv(const std::vector<CaseAnalysis>& cases) {
  std::ostringstream os;
  os << std::setprecision(8)
     << "case,reference,quantity,height_m,x_over_width,case_mean,reference_mean,difference,twice_combined_se,significant\n";
  auto row = [&](const CaseAnalysis& c, const CaseAnalysis& ref, const std::string& q, double z, double x,
                 const CaseEstimate& a, const CaseEstimate& b) {
    const Difference d = compare_cases(a, b);
    os << c.name << "," << ref.name << "," << q << ",";
    put(os, z);
    os << ",";
    put(os, x);
    for (double v : {a.mean, b.mean, d.difference, d.twice_combined_standard_error}) os << ",", put(os, v);
    os << "," << (d.significant ? "yes" : "no") << "\n";
  };
  // Every pair, the first case as reference first: a study asks "vs no lift" and also "which lift
  // model differs from which" (issue 14's claims compare the lift models among themselves).
  for (std::size_t r = 0; r + 1 < cases.size(); ++r) {
    const CaseAnalysis& ref = cases[r];
    for (std::size_t k = r + 1; k < cases.size(); ++k) {
      const CaseAnalysis& c = cases[k];
      const MacGrid& g = c.layout.grid;
      for (const auto& q : kProfileQuantities) {
        for (std::size_t h = 0; h < c.layout.heights_m.size(); ++h) {
          for (int i = 0; i < g.nx; ++i) {
            const std::size_t s = h * static_cast<std::size_t>(g.nx) + static_cast<std::size_t>(i);
            row(c, ref, q.name, c.layout.heights_m[h], (i + 0.5) / g.nx, (c.*q.pooled)[s], (ref.*q.pooled)[s]);
          }
        }
      }
      for (const auto& [d, e] : c.diagnostics) row(c, ref, d.quantity, kNaN, kNaN, e, reference_estimate(ref, d.quantity));
      row(c, ref, "half_solids_height", kNaN, kNaN, c.half_solids_height_m, ref.half_solids_height_m);
    }
  }
  return os.str();
}

void print_comparison(std::ostream& os, const std::vector<CaseAnalysis>& cases) {
  if (cases.empty()) return;
  os << "cases (mean +- standard error: within-run batch means and seed-to-seed spread):\n";
  for (const auto& c : cases) os << "  " << c.name << ": " << c.runs.size() << " run(s)\n";
  if (cases.size() < 2) return;
  const CaseAnalysis& ref = cases.front();
  os << std::setprecision(3);
  for (std::size_t k = 1; k < cases.size(); ++k) {
    const CaseAnalysis& c = cases[k];
    os << c.name << " vs " << ref.name << " (a difference counts when |diff| > 2 combined SE):\n";
    const MacGrid& g = c.layout.grid;
    for (const auto& q : kProfileQuantities) {
      for (std::size_t h = 0; h < c.layout.heights_m.size(); ++h) {
        int significant = 0, compared = 0;
        std::ostringstream where;
        where << std::setprecision(2);
        for (int i = 0; i < g.nx; ++i) {
          const std::size_t s = h * static_cast<std::size_t>(g.nx) + static_cast<std::size_t>(i);
          const Difference d = compare_cases((c.*q.pooled)[s], (ref.*q.pooled)[s]);
          if (!std::isfinite(d.twice_combined_standard_error)) continue;
          ++compared;
          if (d.significant) {
            ++significant;
            where << " " << (i + 0.5) / g.nx << (d.difference > 0 ? "+" : "-");
          }
        }
        os << "  " << std::left << std::setw(16) << q.name << " z = " << std::setw(6) << c.layout.heights_m[h]
           << std::right << ": " << significant << " of " << compared << " x cells differ";
        if (significant > 0) os << " (x/W, sign of the difference:" << where.str() << ")";
        os << "\n";
      }
    }
    for (const auto& [name, a] : c.diagnostics) {
      const CaseEstimate b = reference_estimate(ref, name.quantity);
      if (!std::isfinite(a.mean) || !std::isfinite(b.mean)) continue;
      const Difference diff = compare_cases(a, b);
      os << "  " << std::left << std::setw(30) << name.quantity << std::right << " " << a.mean << " +- "
         << a.standard_error << " vs " << b.mean << " +- " << b.standard_error << " " << name.unit << ": "
         << (!std::isfinite(diff.twice_combined_standard_error) ? "error unknown (too few batches, or a value from one seed of several)"
             : diff.significant                                 ? "differs"
                                                                : "no real difference")
         << "\n";
    }
  }
  os << std::setprecision(6);
}

}  // namespace fluidbed
