#!/usr/bin/python3
"""Checks claims.py's verdicts on synthetic analysis tables (run by ctest as StudyClaims.*).

Four cases on the paper's 10 x cells and three heights, every value with standard error 0.01,
built so that each checked claim holds, fails, or cannot be decided, and the verdict is asserted.
"""
import csv
import math
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import claims  # noqa: E402

SE = 0.01
XS = [(i + 0.5) / 10 for i in range(10)]
CASES = [claims.NO_LIFT, claims.HOERNER, claims.ZASTAWNY, claims.ZDF]


def write_tables(folder, profile, slug):
    """profile(case, quantity, z, x) -> value (NaN: no sample); slug: case -> (mean, SE)."""
    with open(os.path.join(folder, "cases_profiles.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run", "height_m", "x_over_width", "v_z_m_s", "eps_f", "uz2_minus_third",
                    "v_z_se_m_s", "eps_f_se", "uz2_se", "runs"])
        for c in CASES:
            for z in claims.HEIGHTS:
                for x in XS:
                    vals = [profile(c, q, z, x) for q in ["v_z_m_s", "eps_f", "uz2_minus_third"]]
                    w.writerow([c, z, x] + vals + [SE if v == v else math.nan for v in vals] + [2])
    with open(os.path.join(folder, "comparison.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "reference", "quantity", "height_m", "x_over_width", "case_mean", "reference_mean",
                    "difference", "twice_combined_se", "significant"])
        for r, ref in enumerate(CASES):
            for c in CASES[r + 1:]:
                for q in ["v_z_m_s", "eps_f", "uz2_minus_third"]:
                    for z in claims.HEIGHTS:
                        for x in XS:
                            a, b = profile(c, q, z, x), profile(ref, q, z, x)
                            two_se = 2 * math.sqrt(2) * SE if a == a and b == b else math.nan
                            sig = two_se == two_se and abs(a - b) > two_se
                            w.writerow([c, ref, q, z, x, a, b, a - b, two_se, "yes" if sig else "no"])
    with open(os.path.join(folder, "cases_regime.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "quantity", "unit", "mean", "standard_error", "within_run_se", "seed_spread", "runs"])
        for c in CASES:
            w.writerow([c, "slug_fraction", "1", slug[c][0], slug[c][1], slug[c][1], 0, 2])


def paper_world(c, q, z, x):
    """Profiles as the paper describes them."""
    if q == "v_z_m_s":
        if z == 0.075 and c == claims.ZASTAWNY:
            return 0.1 if x < 0.5 else -0.1  # claim 4's circulation
        if c == claims.HOERNER:
            return 0.0  # claim 5: Hoerner is no lift
        return 0.0
    if q == "eps_f":
        return math.nan if z == 0.245 and x > 0.6 else 0.5  # unsampled cells: unknown errors
    return 0.0


def regime_table_failures():
    """compare_regime.py --markdown: bold exactly where a case is more than 2 combined SE from the first."""
    import compare_regime
    ref = {"relative_pressure_fluctuation": {"mean": "0.200", "standard_error": "0.010", "runs": "2"},
           "bed_height_mean": {"mean": "0.180", "standard_error": "0.002", "runs": "2"},
           "slug_fraction": {"mean": "0.25", "standard_error": "nan", "runs": "2"}}
    # 0.060 apart against 2 SE = 2 * hypot(0.01, 0.01) = 0.028: differs; 0.004 against 0.0057: does not.
    other = {"relative_pressure_fluctuation": {"mean": "0.140", "standard_error": "0.010", "runs": "2"},
             "bed_height_mean": {"mean": "0.176", "standard_error": "0.002", "runs": "2"},
             "slug_fraction": {"mean": "0.40", "standard_error": "0.05", "runs": "2"}}
    rows = {line.split(" | ")[0].lstrip("| "): line
            for line in compare_regime.markdown_table([("a", ref), ("b", other)]).splitlines()}
    failures = []
    if "**0.140 ± 0.010**" not in rows.get("relative Δp fluctuation", ""):
        failures.append("regime table: a 6 SE difference is not bold")
    if "**" in rows.get("bed height", "**"):
        failures.append("regime table: a 1.4 SE difference is bold")
    if "(?)" not in rows.get("slug fraction", "") or "**" in rows.get("slug fraction", "**"):
        failures.append("regime table: an unknown error is not marked unknown")
    if "| - | - |" not in rows.get("dominant frequency", ""):
        failures.append("regime table: a measure missing from both analyses is not shown as -")
    with tempfile.TemporaryDirectory() as folder:
        with open(os.path.join(folder, "regime.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["run", "case", "quantity", "unit", "value", "standard_error", "batches"])
            w.writerow(["grid5", "5 x 5 x 50", "bed_height_mean", "m", 0.157, 0.001, 10])
        got = compare_regime.estimate(compare_regime.case_measures(folder, "5 x 5 x 50"), "bed_height_mean")
        if got != (0.157, 0.001, "1"):
            failures.append(f"regime table: a one-run analysis (regime.csv only) read as {got}")
    return failures


def main():
    failures = regime_table_failures()

    def expect(number, want, folder, **kw):
        got = {c.number: c for c in [claims.claim_4(claims.Study(folder)), claims.claim_5(claims.Study(folder)),
                                     claims.claim_7(claims.Study(folder)), claims.claim_12(claims.Study(folder))]}[number]
        if got.verdict != want:
            failures.append(f"claim {number}: {got.verdict}, expected {want} ({kw}); evidence: {got.evidence}")

    no_slugs = {c: (0.0, 0.0) for c in CASES}
    with tempfile.TemporaryDirectory() as d:
        write_tables(d, paper_world, no_slugs)
        expect(4, "agree", d)
        expect(5, "agree", d)
        expect(7, "agree", d)  # 6 known cells per pair, none differs
        expect(12, "agree", d)
    with tempfile.TemporaryDirectory() as d:
        # Hoerner's v_z differs by 5 SE in three cells at 0.155 m (two up, one down); Zastawny circulates the other way; no lift slugs.
        def world(c, q, z, x):
            if q == "v_z_m_s" and c == claims.HOERNER and z == 0.155 and x < 0.3:
                return 0.05 if x < 0.2 else -0.05
            if q == "v_z_m_s" and c == claims.ZASTAWNY and z == 0.075:
                return -0.1 if x < 0.5 else 0.1
            return paper_world(c, q, z, x)
        write_tables(d, world, dict(no_slugs, **{claims.NO_LIFT: (0.3, 0.05)}))
        expect(4, "disagree", d)
        expect(5, "disagree", d)
        expect(12, "disagree", d)
        table = claims.significance_table(claims.Study(d))
        row = next(line for line in table.splitlines() if line.startswith("| v_z_m_s | 0.155 |"))
        if row.split(" | ")[2] != "3 of 10 (0.05+ 0.15+ 0.25-)":
            failures.append(f"significance table: Hoerner's v_z at 0.155 m reads {row!r}")
    with tempfile.TemporaryDirectory() as d:
        # One differing cell is not a differing profile (chance gives it 37 % of the time); a
        # profile with no known cell decides nothing; a slug fraction under 2 SE is no slugging.
        def world(c, q, z, x):
            if q == "v_z_m_s" and c == claims.HOERNER and z == 0.075 and x < 0.1:
                return 0.05
            if q == "v_z_m_s" and c == claims.ZASTAWNY and z == 0.075:
                return math.nan
            return paper_world(c, q, z, x)
        write_tables(d, world, dict(no_slugs, **{claims.NO_LIFT: (0.05, 0.03)}))
        expect(4, "inconclusive", d)
        expect(5, "agree", d)
        expect(12, "agree", d)
    with tempfile.TemporaryDirectory() as d, tempfile.TemporaryDirectory() as earlier:
        # A slug fraction this analysis has without an error (one run of several had it) is taken
        # from an earlier analysis of the same runs, and only then: no lift slugs there, so claim 12
        # flips from inconclusive to disagree.
        write_tables(d, paper_world, dict(no_slugs, **{claims.NO_LIFT: (0.25, math.nan)}))
        write_tables(earlier, paper_world, dict(no_slugs, **{claims.NO_LIFT: (0.3, 0.05), claims.HOERNER: (0.3, 0.05)}))
        expect(12, "inconclusive", d)
        got = claims.claim_12(claims.Study(d, earlier))
        if got.verdict != "disagree" or not any(earlier in e for e in got.evidence):
            failures.append(f"claim 12 with --regime-from: {got.verdict}; evidence: {got.evidence}")
        if claims.Study(d, earlier).regime[(claims.HOERNER, "slug_fraction")][0] != 0.0:
            failures.append("--regime-from replaced a value the analysis has")
    with tempfile.TemporaryDirectory() as early, tempfile.TemporaryDirectory() as late:
        # Claim 11 on the two windows of one run (no case tables, the run's own profiles.csv and
        # regime.csv): the same profiles agree; v_z at 0.075 m moved by 5 SE in three cells disagrees.
        def write_run(folder, shift):
            with open(os.path.join(folder, "profiles.csv"), "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(["run", "height_m", "x_over_width", "v_z_m_s", "eps_f", "uz2_minus_third",
                            "v_z_se_m_s", "eps_f_se", "uz2_se"])
                for z in claims.HEIGHTS:
                    for x in XS:
                        vz = 0.1 + (shift if z == 0.075 and x < 0.3 else 0.0)
                        w.writerow(["zdf_s2017", z, x, vz, 0.5, 0.0, SE, SE, SE])
            with open(os.path.join(folder, "regime.csv"), "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(["run", "case", "quantity", "unit", "value", "standard_error", "batches"])
                w.writerow(["zdf_s2017", claims.ZDF, "slug_fraction", "1", 0, 0, 13])
        write_run(early, 0.0)
        write_run(late, 0.0)
        if claims.claim_11(claims.Study(early), (early, late)).verdict != "agree":
            failures.append("claim 11, one run, equal windows: not agree")
        write_run(late, 5 * SE)
        got = claims.claim_11(claims.Study(early), (early, late))
        if got.verdict != "disagree" or not any("1 of 9 profiles" in e for e in got.evidence):
            failures.append(f"claim 11, one run, v_z moved: {got.verdict}; evidence: {got.evidence}")
        if claims.Study(late).regime[(claims.ZDF, "slug_fraction")] != (0.0, 0.0, 1):
            failures.append("one-run analysis: the slug fraction was not read from regime.csv")
    for f in failures:
        print("FAIL", f)
    print(f"{'FAILED' if failures else 'passed'}: claims.py verdicts on synthetic tables")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
