#!/usr/bin/python3
"""Bubbling check of a paper-case run: mean, spread and dominant frequency of the bed pressure
drop after start-up, against the buoyant bed weight per area, with a figure of the pressure drop
and the bed height over time. Like with like: the measured pressure drop includes the gas head
rho_f g (z_high - z_low) between the taps (5.886 Pa for the paper's 0 and 0.5 m taps in air), which
is taken off before the comparison (`fluidbed analyze` prints the head of any run).

Usage: /usr/bin/python3 scripts/validation/bubbling.py RUN_DIR [--from 0.5] [--weight 790.9] [--gas-head 5.886]
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_dir")
    parser.add_argument("--from", dest="t0", type=float, default=0.5, help="start of the statistics, s")
    parser.add_argument("--weight", type=float, default=790.9, help="bed weight per area, Pa")
    parser.add_argument("--gas-head", type=float, default=5.886,
                        help="rho_f g (z_high - z_low) of the pressure taps, Pa (taken off the measured drop)")
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    with open(f"{args.run_dir}/timeseries.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["time_s"]) for r in rows])
    dp = np.array([float(r["pressure_drop_pa"]) for r in rows]) - args.gas_head
    h = np.array([float(r["bed_height_m"]) for r in rows])
    keep = t >= args.t0
    if keep.sum() < 16:
        raise SystemExit(f"only {keep.sum()} rows after t = {args.t0} s: run longer or lower --from")
    x = dp[keep] - dp[keep].mean()
    spectrum = np.abs(np.fft.rfft(x * np.hanning(len(x))))
    freqs = np.fft.rfftfreq(len(x), d=float(np.median(np.diff(t[keep]))))
    dominant = freqs[1:][np.argmax(spectrum[1:])]
    mean = dp[keep].mean()
    print(f"t >= {args.t0} s: bed pressure drop (gas head {args.gas_head:.3f} Pa taken off) mean {mean:.1f} Pa ({100 * (mean / args.weight - 1):+.1f} % of the bed "
          f"weight {args.weight:.1f} Pa), std {dp[keep].std():.1f} Pa, dominant frequency {dominant:.2f} Hz; "
          f"bed height mean {h[keep].mean():.3f} m, min {h[keep].min():.3f}, max {h[keep].max():.3f}")
    fig, (a, b) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    a.plot(t, dp, lw=0.6)
    a.axhline(args.weight, color="k", ls="--", lw=0.8, label="bed weight / area")
    a.set_ylabel("pressure drop (Pa)")
    a.legend(fontsize=8)
    b.plot(t, h, lw=0.6)
    b.set_ylabel("bed height (m)")
    b.set_xlabel("time (s)")
    for ax in (a, b):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    out = args.out or f"{args.run_dir}/bubbling.png"
    fig.savefig(out, dpi=120)
    print(f"figure: {out}")


if __name__ == "__main__":
    main()
