#!/usr/bin/python3
"""Cases' regime measures, each from its own analysis, by the project's rule: a difference is real
when |a - b| > 2 sqrt(SE_a^2 + SE_b^2) (docs/analysis.md). For cases `fluidbed analyze` cannot
compare in one call, e.g. runs on different grids (their profile cells differ), and for the
regime tables of docs/study.md (--markdown: every case against the first, bold where it differs).

  /usr/bin/python3 scripts/study/compare_regime.py A/cases_regime.csv "CASE A" B/cases_regime.csv "CASE B"
  /usr/bin/python3 scripts/study/compare_regime.py --markdown A "CASE A" B "CASE B" [C "CASE C" ...]

Each table is a cases_regime.csv, or an analysis folder: its cases_regime.csv, else (one run) its regime.csv.
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from claims import twice_combined_se  # noqa: E402

# (quantity in cases_regime.csv, row name, scale to the shown unit, format of mean and SE)
TABLE_ROWS = [
    ("bed_pressure_drop_over_weight", "bed pressure drop / buoyant weight", 1, "{:.3f} ± {:.3f}"),
    ("relative_pressure_fluctuation", "relative Δp fluctuation", 1, "{:.3f} ± {:.3f}"),
    ("dominant_frequency", "dominant frequency", 1, "{:.2f} ± {:.2f} Hz"),
    ("bed_height_mean", "bed height", 1, "{:.3f} ± {:.3f} m"),
    ("bed_height_std", "its std", 1000, "{:.1f} ± {:.1f} mm"),
    ("half_solids_height", "half height of the solids profile", 1, "{:.3f} ± {:.3f} m"),
    ("slug_fraction", "slug fraction", 1, "{:.3f} ± {:.3f}"),
    ("floor_share", "floor share of the weight", 1, "{:.3f} ± {:.3f}"),
    ("side_wall_share", "side walls' share", 1, "{:.3f} ± {:.3f}"),
]


def case_measures(path, case):
    """The case's measures from cases_regime.csv, or from regime.csv where an analysis of a single run
    wrote no case table (its value and within-run error, 1 run)."""
    if os.path.isdir(path):
        pooled = os.path.join(path, "cases_regime.csv")
        path = pooled if os.path.exists(pooled) else os.path.join(path, "regime.csv")
    with open(path, newline="") as f:
        rows = {r["quantity"]: r for r in csv.DictReader(f) if r["case"] == case}
    for r in rows.values():
        if "mean" not in r:
            r.update(mean=r["value"], runs="1")
    if not rows:
        sys.exit(f"{path}: no case named {case!r}")
    return rows


def estimate(rows, quantity):
    """(mean, standard error, runs) of one measure; NaN where the analysis has none."""
    r = rows.get(quantity)
    if r is None:
        return math.nan, math.nan, ""
    return float(r["mean"]), float(r["standard_error"]), r["runs"]


def differs(a, b):
    """True / False by the 2-SE rule, None where either error is unknown."""
    two_se = twice_combined_se(a[1], b[1])
    if math.isnan(two_se) or math.isnan(a[0] - b[0]):
        return None
    return abs(a[0] - b[0]) > two_se


def markdown_table(cases):
    """cases: [(name, measures)], the first the reference. Bold: differs from it; '(?)': unknown."""
    def header(name, measures):
        runs = estimate(measures, TABLE_ROWS[0][0])[2]
        return f"{name} ({runs} run{'' if runs == '1' else 's'})"
    lines = ["| quantity | " + " | ".join(header(name, m) for name, m in cases) + " |", "|---|" + "---|" * len(cases)]
    for quantity, label, scale, fmt in TABLE_ROWS:
        ref = estimate(cases[0][1], quantity)
        cells = []
        for i, (_, m) in enumerate(cases):
            e = estimate(m, quantity)
            if math.isnan(e[0]):
                cells.append("-")
                continue
            text = fmt.format(e[0] * scale, e[1] * scale).replace("± nan", "± ?")
            verdict = differs(e, ref) if i > 0 else False
            cells.append(f"**{text}**" if verdict else text + (" (?)" if verdict is None else ""))
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--markdown", action="store_true", help="a table of every case against the first")
    p.add_argument("table_and_case", nargs="+", metavar="TABLE CASE")
    a = p.parse_args()
    args = a.table_and_case
    if len(args) % 2 or len(args) < 4 or (not a.markdown and len(args) != 4):
        p.error("give TABLE CASE pairs: two of them, or two or more with --markdown")
    cases = [(args[i + 1], case_measures(args[i], args[i + 1])) for i in range(0, len(args), 2)]
    if a.markdown:
        print(markdown_table(cases))
        return
    (name_a, ma), (name_b, mb) = cases
    print(f"{name_a} vs {name_b}:")
    for q, ra in ma.items():
        if q not in mb:
            continue
        ea, eb = estimate(ma, q), estimate(mb, q)
        two_se = twice_combined_se(ea[1], eb[1])
        verdict = {None: "error unknown", True: "differs", False: "no real difference"}[differs(ea, eb)]
        print(f"  {q:32s} {ea[0]:.4g} ± {ea[1]:.2g} ({ra['runs']} runs) vs {eb[0]:.4g} ± {eb[1]:.2g} "
              f"({mb[q]['runs']} runs): difference {ea[0] - eb[0]:.3g}, 2 SE {two_se:.3g}: {verdict}")


if __name__ == "__main__":
    main()
