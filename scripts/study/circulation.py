#!/usr/bin/python3
"""How the recirculation of one run develops (issue 14, claim 11): the Eq. 15 v_z profile at one
height in consecutive windows of W seconds, from the run's profiles.h5, and two numbers per window
that tell the circulation's form apart:
  A = mean v_z of the three cells at small x (x/W < 0.3) - mean of the three at large x (> 0.7):
      a single roll, up one side and down the other, has |A| large;
  C = mean of the two centre cells - mean of the two wall cells: a central up-flow with down-flow
      at both walls has C > 0.
Works on a run folder or a kept results folder (profiles.h5, config.json, summary.json and
timeseries.csv or timeseries_every_10th_row.csv), through `fluidbed analyze --from T --to T+W`.

  /usr/bin/python3 scripts/study/circulation.py RUN_DIR --csv OUT.csv [--png OUT.png] [--window 1] [--height 0.075]
  /usr/bin/python3 scripts/study/circulation.py --from-csv OUT.csv --png OUT.png     # redraw only
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def measure(run_dir, window_s, height_m, fluidbed):
    with open(os.path.join(run_dir, "summary.json")) as f:
        end_s = json.load(f)["simulated_time_s"]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        t = 0.0
        while t + window_s <= end_s + 1e-9:
            out = os.path.join(tmp, f"w{t:g}")
            cmd = [fluidbed, "analyze", run_dir, "--from", f"{t:g}", "--to", f"{t + window_s:g}", "--no-plots", "--out", out]
            r = subprocess.run(cmd, capture_output=True, text=True)
            if r.returncode != 0:
                sys.exit(f"{' '.join(cmd)}: {r.stderr.strip()}")
            with open(os.path.join(out, "profiles.csv"), newline="") as f:
                for p in csv.DictReader(f):
                    if abs(float(p["height_m"]) - height_m) > 1e-9:
                        continue
                    rows.append(dict(window_from_s=t, window_to_s=t + window_s, height_m=p["height_m"],
                                     x_over_width=p["x_over_width"], v_z_m_s=p["v_z_m_s"], v_z_se_m_s=p["v_z_se_m_s"]))
            t += window_s
    if t == 0.0:
        sys.exit(f"{run_dir}: the run ({end_s:g} s) is shorter than one window of {window_s:g} s")
    if not rows:
        sys.exit(f"{run_dir}: no profile at z = {height_m:g} m (the run's analysis.heights)")
    return rows


def form_numbers(rows):
    """(window_from, window_to, A, C) per window, from the ten x cells in order."""
    by_window = {}
    for r in rows:
        by_window.setdefault((float(r["window_from_s"]), float(r["window_to_s"])), []).append(
            (float(r["x_over_width"]), float(r["v_z_m_s"])))
    out = []
    for (a, b), cells in sorted(by_window.items()):
        v = [value for _, value in sorted(cells)]
        if len(v) != 10:
            sys.exit(f"window {a}-{b} s: {len(v)} x cells, expected 10")
        out.append((a, b, sum(v[:3]) / 3 - sum(v[7:]) / 3, (v[4] + v[5]) / 2 - (v[0] + v[9]) / 2))
    return out


def plot(rows, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    numbers = form_numbers(rows)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    mid = [(a + b) / 2 for a, b, _, _ in numbers]
    ax1.plot(mid, [n[2] for n in numbers], "o-", label="A: small x minus large x")
    ax1.plot(mid, [n[3] for n in numbers], "s-", label="C: centre minus walls")
    ax1.axhline(0, color="grey", lw=0.5)
    ax1.set_xlabel("window centre, s")
    ax1.set_ylabel("v_z difference, m/s")
    ax1.legend()
    ax1.set_title(f"circulation form at z = {rows[0]['height_m']} m")
    cmap = plt.get_cmap("viridis")
    for k, (a, b, _, _) in enumerate(numbers):
        cells = sorted((float(r["x_over_width"]), float(r["v_z_m_s"])) for r in rows
                       if float(r["window_from_s"]) == a)
        ax2.plot([c[0] for c in cells], [c[1] for c in cells], color=cmap(k / max(1, len(numbers) - 1)),
                 label=f"{a:g}-{b:g} s" if k in (0, len(numbers) // 2, len(numbers) - 1) else None)
    ax2.axhline(0, color="grey", lw=0.5)
    ax2.set_xlabel("x / W")
    ax2.set_ylabel("v_z, m/s")
    ax2.legend(title="window (colour: time)")
    ax2.set_title("v_z profile per window")
    fig.tight_layout()
    fig.savefig(png, dpi=110)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run_dir", nargs="?")
    p.add_argument("--csv", help="write the per-window profiles here")
    p.add_argument("--from-csv", help="redraw from a CSV this script wrote")
    p.add_argument("--png")
    p.add_argument("--window", type=float, default=1.0, help="window length, s (default 1)")
    p.add_argument("--height", type=float, default=0.075, help="height of the profile, m (default 0.075)")
    p.add_argument("--fluidbed", default=os.path.join(ROOT, "build", "fluidbed"))
    a = p.parse_args()
    if a.from_csv:
        with open(a.from_csv, newline="") as f:
            rows = list(csv.DictReader(f))
    else:
        if not a.run_dir or not a.csv:
            p.error("give RUN_DIR and --csv, or --from-csv")
        if a.window <= 0:
            p.error(f"--window {a.window}: expected a length > 0 s")
        rows = measure(a.run_dir, a.window, a.height, a.fluidbed)
        tmp = a.csv + ".tmp"
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
        os.replace(tmp, a.csv)
    for a_s, b_s, asym, centre in form_numbers(rows):
        print(f"{a_s:5g}-{b_s:<5g} s: A = {asym:6.3f} m/s, C = {centre:6.3f} m/s")
    if a.png:
        plot(rows, a.png)


if __name__ == "__main__":
    main()
