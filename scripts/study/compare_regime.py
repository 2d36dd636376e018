#!/usr/bin/python3
"""Two cases' regime measures, each from its own analysis, by the project's rule: a difference is
real when |a - b| > 2 sqrt(SE_a^2 + SE_b^2) (docs/analysis.md). For cases `fluidbed analyze` cannot
compare in one call, e.g. runs on different grids (their profile cells differ).

  /usr/bin/python3 scripts/study/compare_regime.py A/cases_regime.csv "CASE A" B/cases_regime.csv "CASE B"
"""
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from claims import twice_combined_se  # noqa: E402


def case_measures(path, case):
    with open(path, newline="") as f:
        rows = {r["quantity"]: r for r in csv.DictReader(f) if r["case"] == case}
    if not rows:
        sys.exit(f"{path}: no case named {case!r}")
    return rows


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    a = case_measures(sys.argv[1], sys.argv[2])
    b = case_measures(sys.argv[3], sys.argv[4])
    print(f"{sys.argv[2]} vs {sys.argv[4]}:")
    for q, ra in a.items():
        if q not in b:
            continue
        ma, sa, mb, sb = (float(x) for x in (ra["mean"], ra["standard_error"], b[q]["mean"], b[q]["standard_error"]))
        two_se = twice_combined_se(sa, sb)
        verdict = "error unknown" if math.isnan(two_se) or math.isnan(ma - mb) else \
            ("differs" if abs(ma - mb) > two_se else "no real difference")
        print(f"  {q:32s} {ma:.4g} ± {sa:.2g} ({ra['runs']} runs) vs {mb:.4g} ± {sb:.2g} ({b[q]['runs']} runs): "
              f"difference {ma - mb:.3g}, 2 SE {two_se:.3g}: {verdict}")


if __name__ == "__main__":
    main()
