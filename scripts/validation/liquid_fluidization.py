#!/usr/bin/python3
"""Liquid fluidization: measured against predicted void fraction of the expanded bed.

Runs, from the repository root and each only if its output is missing (all resumable):
  1. the settled bed, configs/validation/liquid_bed.json;
  2. the sweep configs/validation/liquid_fluidization_sweep.json (four superficial velocities,
     drag exponents 1-chi and 2-chi; one run at a time, 1 thread);
then `fluidbed expansion` on every run of the sweep, which measures the mean void fraction of the
middle of the bed (time-averaged over the snapshots of the window) and solves the drag closure's
balance for the void fraction at that U (post/homogeneous_expansion.cpp). Prints the table of
docs/validation.md, writes it as CSV and draws eps against U.

Usage: /usr/bin/python3 scripts/validation/liquid_fluidization.py [--from 5] [--fluidbed build/fluidbed]
           [--csv results/liquid_fluidization/expansion.csv] [--figure docs/figures/liquid_fluidization.png]
"""
import argparse
import csv
import io
import json
import os
import re
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

BED = "configs/validation/liquid_bed.json"
SWEEP = "configs/validation/liquid_fluidization_sweep.json"
TOLERANCE = 0.02  # the issue's criterion: measured within 2 % of the closure balance


def run(command):
    print("+ " + " ".join(command), flush=True)
    subprocess.run(["nice", "-n", "10"] + command, check=True)


def sweep_runs():
    # The sweep file has // comments, like every config.
    text = open(SWEEP).read()
    text = re.sub(r"^\s*//.*$", "", text, flags=re.M)
    sweep = json.loads(text)
    return [os.path.join(sweep["output_dir"], r["name"]) for r in sweep["runs"]]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--fluidbed", default="build/fluidbed")
    parser.add_argument("--from", dest="t0", type=float, default=5.0, help="start of the averaging window, s")
    parser.add_argument("--csv", default="results/liquid_fluidization/expansion.csv")
    parser.add_argument("--figure", default="docs/figures/liquid_fluidization.png")
    parser.add_argument("--markdown", action="store_true", help="also print the table as docs/validation.md has it")
    args = parser.parse_args()

    if not os.path.exists("runs/validation/liquid_bed/initial.h5"):
        run([args.fluidbed, "run", BED, "--threads", "1"])
    runs = sweep_runs()
    if not all(os.path.exists(os.path.join(r, "final.h5")) for r in runs):
        run([args.fluidbed, "sweep", SWEEP, "--jobs", "1", "--threads", "1", "--no-analysis"])

    out = subprocess.run([args.fluidbed, "expansion", *runs, "--from", str(args.t0), "--csv"], check=True,
                         capture_output=True, text=True).stdout
    os.makedirs(os.path.dirname(args.csv) or ".", exist_ok=True)
    with open(args.csv, "w") as f:
        f.write(out)
    rows = list(csv.DictReader(io.StringIO(out)))

    print(f"window {args.t0:g} s to the end; measured: mean eps_f of the middle cell layers (+- std over the "
          f"snapshots); predicted: the drag closure carrying the buoyant weight")
    print(f"{'exponent':>8} {'U m/s':>7} {'zone m':>12} {'eps measured':>17} {'halves':>13} {'eps predicted':>13} "
          f"{'diff %':>7} {'eps(N,H)':>9} {'diff %':>7} {'u_z^2':>6} {'walls %':>7}")
    failed = 0
    for r in rows:
        diff = float(r["relative_difference"])
        diff_h = float(r["eps_from_height"]) / float(r["eps_predicted"]) - 1
        ok = abs(diff) <= TOLERANCE
        failed += not ok
        print(f"{r['drag_voidage_exponent']:>8} {float(r['superficial_velocity_m_s']):7.3f} "
              f"{float(r['zone_low_m']):5.3f}-{float(r['zone_high_m']):5.3f} "
              f"{float(r['eps_measured']):8.4f} +- {float(r['eps_measured_std']):.4f} "
              f"{float(r['eps_first_half']):6.4f}/{float(r['eps_second_half']):6.4f} "
              f"{float(r['eps_predicted']):13.4f} {100 * diff:+7.2f} {float(r['eps_from_height']):9.4f} "
              f"{100 * diff_h:+7.2f} {float(r['uz2']):6.3f} {100 * float(r['side_wall_support']):7.2f}"
              f"{'' if ok else '  > 2 %'}")
    print(f"written: {args.csv}")
    if args.markdown:
        print("| exponent | U (m/s) | zone (m) | eps measured ± std | 1st / 2nd half | eps predicted | difference "
              "| eps from N, H | difference | u_z^2 |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        for r in rows:
            diff_h = float(r["eps_from_height"]) / float(r["eps_predicted"]) - 1
            print(f"| {r['drag_voidage_exponent']} | {float(r['superficial_velocity_m_s']):.3f} "
                  f"| {float(r['zone_low_m']):.2f}-{float(r['zone_high_m']):.2f} "
                  f"| {float(r['eps_measured']):.4f} ± {float(r['eps_measured_std']):.4f} "
                  f"| {float(r['eps_first_half']):.3f} / {float(r['eps_second_half']):.3f} "
                  f"| {float(r['eps_predicted']):.4f} | **{100 * float(r['relative_difference']):+.1f} %** "
                  f"| {float(r['eps_from_height']):.4f} | {100 * diff_h:+.1f} % | {float(r['uz2']):.2f} |")

    fig, ax = plt.subplots(figsize=(6, 4))
    for exponent, colour in (("1-chi", "C0"), ("2-chi", "C1")):
        sel = [r for r in rows if r["drag_voidage_exponent"] == exponent]
        if not sel:
            continue
        u = [float(r["superficial_velocity_m_s"]) for r in sel]
        ax.errorbar(u, [float(r["eps_measured"]) for r in sel], yerr=[float(r["eps_measured_std"]) for r in sel],
                    fmt="o", color=colour, label=f"measured (middle of the bed), {exponent}")
        ax.plot(u, [float(r["eps_from_height"]) for r in sel], "x", color=colour, label=f"measured (N, bed height), {exponent}")
        ax.plot(u, [float(r["eps_predicted"]) for r in sel], "-", color=colour, label=f"closure balance, {exponent}")
    ax.set_xlabel("superficial velocity U (m/s)")
    ax.set_ylabel("void fraction of the expanded bed")
    ax.set_title("Liquid fluidization of 800 paper rods (rho_f 1000, mu 1e-3)")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.figure, dpi=120)
    print(f"figure: {args.figure}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
