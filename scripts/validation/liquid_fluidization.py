#!/usr/bin/python3
"""Liquid fluidization: measured against predicted void fraction of the expanded bed.

Runs, from the repository root and each only if its output is missing (all resumable):
  1. the settled bed, configs/validation/liquid_bed.json;
  2. the sweep configs/validation/liquid_fluidization_sweep.json (superficial velocities from near
     minimum fluidization to 0.7 of a flat rod's terminal velocity, drag exponents 1-chi and 2-chi;
     two runs at a time, 1 thread each);
then `fluidbed expansion` on every run of the sweep, which measures the mean void fraction of the
middle of the bed (time-averaged over the snapshots of the window, with its batch-means standard
error), solves the drag closure's balance for the void fraction at that U, and says how far the
bed is from the homogeneous state the balance assumes (post/homogeneous_expansion.cpp). Prints the
table of docs/validation.md, writes it as CSV, draws eps against U and the difference against the
circulation, and fits, per exponent, the difference against the circulation: its value at zero
circulation is the check (docs/validation.md, "Liquid fluidization").

Exit status 0 when the check passes: for each exponent the zero-circulation difference is within
2 %, and every homogeneous run (neither layered nor
circulating, thresholds below) is within 2 %.

Usage: /usr/bin/python3 scripts/validation/liquid_fluidization.py [--from 5] [--fluidbed build/fluidbed]
           [--csv results/liquid_fluidization/expansion.csv] [--figure docs/figures/liquid_fluidization.png]
           [--markdown]
"""
import argparse
import csv
import io
import json
import os
import re
import subprocess
import sys

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

BED = "configs/validation/liquid_bed.json"
SWEEP = "configs/validation/liquid_fluidization_sweep.json"
TOLERANCE = 0.02  # the issue's criterion: measured within 2 % of the closure balance
# A bed is "layered" when the time-mean eps_f of the middle zone's cell layers differ by more than
# this (standard deviation over the layers): the grid-pinned dense/loose layers near minimum
# fluidization, 0.03-0.07 where seen, against 0.002-0.015 elsewhere.
LAYERED_SPREAD = 0.02
# "Circulating" when the rms over the columns of cells of the rods' time-mean v_z exceeds this:
# about the rods' own v_z fluctuation in the runs that do not circulate (1.0-1.5 cm/s), i.e. a mean
# flow as strong as the random one. The fit below needs no such threshold.
CIRCULATING_VZ = 0.01  # m/s


def run(command):
    print("+ " + " ".join(command), flush=True)
    subprocess.run(command, check=True)


def sweep_runs():
    # The sweep file has // comments, like every config.
    text = open(SWEEP).read()
    text = re.sub(r"^\s*//.*$", "", text, flags=re.M)
    sweep = json.loads(text)
    return [os.path.join(sweep["output_dir"], r["name"]) for r in sweep["runs"]]


def state(r):
    # A circulating bed's layers differ too (the loop's turns), so circulation is asked first.
    if float(r["column_rod_vz_rms_m_s"]) > CIRCULATING_VZ:
        return "circulating"
    if float(r["layer_eps_spread"]) > LAYERED_SPREAD:
        return "layered"
    return "homogeneous"


def zero_circulation_fit(rows):
    """Least squares of the difference against the circulation (column rms of v_z), weighted by
    1 / SE^2, over the runs that are not layered; returns (intercept, its SE, slope, n)."""
    sel = [r for r in rows if state(r) != "layered"]
    if len(sel) < 3:
        return float("nan"), float("nan"), float("nan"), len(sel)
    c = np.array([float(r["column_rod_vz_rms_m_s"]) for r in sel])
    d = np.array([float(r["relative_difference"]) for r in sel])
    w = 1.0 / np.array([float(r["relative_difference_se"]) for r in sel]) ** 2
    a = np.vstack([np.ones_like(c), c]).T
    cov = np.linalg.inv(a.T @ (w[:, None] * a))
    beta = cov @ a.T @ (w * d)
    residual = d - a @ beta
    # Scaled by the fit's own scatter: the batch-means SEs do not hold the bed-to-bed spread.
    scale = max(1.0, float(residual @ (w * residual)) / (len(c) - 2))
    return beta[0], np.sqrt(scale * cov[0, 0]), beta[1], len(c)


def orientation_sorting(run_dir, t0):
    """Mean v_z of the middle zone's rods by orientation class (u_z^2), over the window."""
    vz, uz2 = [], []
    folder = os.path.join(run_dir, "snapshots")
    for name in sorted(os.listdir(folder)):
        with h5py.File(os.path.join(folder, name), "r") as f:
            if f.attrs["time"] < t0 - 1e-9:
                continue
            x = f["particles/position"][...]
            v = f["particles/velocity"][...]
            a = f["particles/axis"][...]
        h = 2.0 * x[:, 2].mean()
        sel = (x[:, 2] > 0.25 * h) & (x[:, 2] < 0.75 * h)
        vz.append(v[sel, 2])
        uz2.append(a[sel, 2] ** 2)
    vz, uz2 = np.concatenate(vz), np.concatenate(uz2)
    edges = [0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0 + 1e-12]
    classes = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (uz2 >= lo) & (uz2 < hi)
        classes.append((lo, min(hi, 1.0), m.mean(), vz[m].mean() if m.any() else float("nan")))
    return classes, np.corrcoef(vz, uz2)[0, 1]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--fluidbed", default="build/fluidbed")
    parser.add_argument("--from", dest="t0", type=float, default=5.0, help="start of the averaging window, s")
    parser.add_argument("--csv", default="results/liquid_fluidization/expansion.csv")
    parser.add_argument("--figure", default="docs/figures/liquid_fluidization.png")
    parser.add_argument("--markdown", action="store_true", help="also print the table as docs/validation.md has it")
    args = parser.parse_args()

    if not os.path.exists("runs/validation/liquid_bed/initial.h5"):
        run([args.fluidbed, "run", BED, "--threads", "2"])  # the bed of the committed results
    runs = sweep_runs()
    if not all(os.path.exists(os.path.join(r, "final.h5")) for r in runs):
        run([args.fluidbed, "sweep", SWEEP, "--jobs", "2", "--threads", "2", "--no-analysis"])

    out = subprocess.run([args.fluidbed, "expansion", *runs, "--from", str(args.t0), "--csv"], check=True,
                         capture_output=True, text=True).stdout
    os.makedirs(os.path.dirname(args.csv) or ".", exist_ok=True)
    with open(args.csv, "w") as f:
        f.write(out)
    rows = list(csv.DictReader(io.StringIO(out)))

    print(f"window {args.t0:g} s to the end; measured: mean eps_f of the middle cell layers (+- its batch-means SE "
          f"in the difference); predicted: the drag closure carrying the buoyant weight")
    print(f"{'exponent':>8} {'U m/s':>7} {'eps measured':>12} {'eps predicted':>13} {'diff %':>13} {'eps(N,H)':>9} "
          f"{'u_z^2':>6} {'col v_z mm/s':>12} {'layers':>7}  state")
    failed = 0
    for r in rows:
        diff, se = float(r["relative_difference"]), float(r["relative_difference_se"])
        homogeneous = state(r) == "homogeneous"
        bad = homogeneous and abs(diff) > TOLERANCE
        failed += bad
        print(f"{r['drag_voidage_exponent']:>8} {float(r['superficial_velocity_m_s']):7.3f} "
              f"{float(r['eps_measured']):12.4f} {float(r['eps_predicted']):13.4f} "
              f"{100 * diff:+6.2f} +- {100 * se:4.2f} {float(r['eps_from_height']):9.4f} {float(r['uz2']):6.3f} "
              f"{1e3 * float(r['column_rod_vz_rms_m_s']):12.1f} {float(r['layer_eps_spread']):7.3f}  {state(r)}"
              f"{'  > 2 %' if bad else ''}")
    print(f"written: {args.csv}")

    fits = {}
    for exponent in ("1-chi", "2-chi"):
        sel = [r for r in rows if r["drag_voidage_exponent"] == exponent]
        if not sel:
            continue
        fits[exponent] = zero_circulation_fit(sel)
        a, a_se, b, n = fits[exponent]
        ok = abs(a) <= TOLERANCE
        failed += not ok
        print(f"{exponent}: difference = {100 * a:+.2f} +- {100 * a_se:.2f} % {'+' if b >= 0 else '-'} "
              f"{0.1 * abs(b):.3f} % per mm/s of circulation ({n} runs that are not layered); at zero circulation "
              f"{'within' if ok else 'NOT within'} 2 %")

    examples = [r for r in rows if r["drag_voidage_exponent"] == "1-chi"]
    for r in (min(examples, key=lambda r: float(r["column_rod_vz_rms_m_s"]) + 10 * (state(r) == "layered")),
              max(examples, key=lambda r: float(r["column_rod_vz_rms_m_s"]))):
        classes, corr = orientation_sorting(os.path.join(os.path.dirname(runs[0]), r["run"]), args.t0)
        print(f"{r['run']} ({state(r)}): rods' mean v_z by u_z^2 (middle zone, {args.t0:g} s on): " +
              ", ".join(f"{lo:.1f}-{hi:.1f}: {100 * share:.0f} % of rods at {1e3 * v:+.1f} mm/s"
                        for lo, hi, share, v in classes) + f"; correlation(v_z, u_z^2) {corr:+.2f}")

    if args.markdown:
        print("| exponent | U (m/s) | eps measured ± std | 1st / 2nd half | eps predicted | difference ± SE "
              "| eps from N, H | u_z^2 | column v_z rms (mm/s) | layer spread | state |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
        for r in rows:
            print(f"| {r['drag_voidage_exponent']} | {float(r['superficial_velocity_m_s']):.3f} "
                  f"| {float(r['eps_measured']):.4f} ± {float(r['eps_measured_std']):.4f} "
                  f"| {float(r['eps_first_half']):.3f} / {float(r['eps_second_half']):.3f} "
                  f"| {float(r['eps_predicted']):.4f} "
                  f"| **{100 * float(r['relative_difference']):+.1f}** ± {100 * float(r['relative_difference_se']):.1f} % "
                  f"| {float(r['eps_from_height']):.4f} | {float(r['uz2']):.2f} "
                  f"| {1e3 * float(r['column_rod_vz_rms_m_s']):.1f} | {float(r['layer_eps_spread']):.3f} | {state(r)} |")

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4))
    for exponent, colour in (("1-chi", "C0"), ("2-chi", "C1")):
        sel = [r for r in rows if r["drag_voidage_exponent"] == exponent]
        if not sel:
            continue
        u = [float(r["superficial_velocity_m_s"]) for r in sel]
        ax.errorbar(u, [float(r["eps_measured"]) for r in sel],
                    yerr=[2 * float(r["relative_difference_se"]) * float(r["eps_measured"]) for r in sel],
                    fmt="o", color=colour, label=f"measured (middle of the bed, ±2 SE), {exponent}")
        ax.plot(u, [float(r["eps_predicted"]) for r in sel], "-", color=colour, label=f"closure balance, {exponent}")
        for marker, st in (("o", "homogeneous"), ("s", "circulating"), ("^", "layered")):
            pts = [r for r in sel if state(r) == st]
            bx.errorbar([1e3 * float(r["column_rod_vz_rms_m_s"]) for r in pts],
                        [100 * float(r["relative_difference"]) for r in pts],
                        yerr=[200 * float(r["relative_difference_se"]) for r in pts], fmt=marker, color=colour,
                        label=f"{exponent}, {st}")
        a, a_se, b, _ = fits[exponent]
        c = np.linspace(0, max(float(r["column_rod_vz_rms_m_s"]) for r in sel), 2)
        bx.plot(1e3 * c, 100 * (a + b * c), "--", color=colour,
                label=f"{exponent} fit: {100 * a:+.1f} ± {100 * a_se:.1f} % at zero circulation")
    ax.set_xlabel("superficial velocity U (m/s)")
    ax.set_ylabel("void fraction of the expanded bed")
    ax.set_title("Liquid fluidization of 800 paper rods (rho_f 1000, mu 1e-3)", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    bx.axhspan(-100 * TOLERANCE, 100 * TOLERANCE, color="0.9")
    bx.set_xlabel("circulation: rms over cell columns of the rods' time-mean v_z (mm/s)")
    bx.set_ylabel("measured / predicted eps - 1 (%), ±2 SE")
    bx.legend(fontsize=6)
    bx.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.figure, dpi=120)
    print(f"figure: {args.figure}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
