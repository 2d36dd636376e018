#!/usr/bin/python3
"""Bed diagnostics figure from the CSVs of `fluidbed analyze` / `fluidbed sweep`: the bed's
pressure drop (measured minus the gas head between the taps) and the bed height over time (one line
per run, the averaging window shaded, the buoyant bed weight per area dashed), the normalised power
spectrum of the pressure drop in the window and, with --axial, the time-mean axial solids-fraction
profile (band: +-2 standard errors).

Usage: /usr/bin/python3 scripts/plot_bed.py --series bed_series.csv --spectrum pressure_spectrum.csv
                                            --stats bed_diagnostics.csv [--axial axial_profile.csv]
                                            --out bed.png [--fmax 20]
"""
import argparse
import csv
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def num(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def by_run(path):
    runs = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            runs.setdefault(row["run"], []).append(row)
    return runs


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--series", required=True, help="bed_series.csv")
    parser.add_argument("--spectrum", required=True, help="pressure_spectrum.csv")
    parser.add_argument("--stats", required=True, help="bed_diagnostics.csv")
    parser.add_argument("--axial", help="axial_profile.csv (adds a panel)")
    parser.add_argument("--out", required=True, help="PNG file")
    parser.add_argument("--fmax", type=float, default=20.0, help="upper end of the spectrum axis, Hz")
    parser.add_argument("--dpi", type=int, default=130)
    args = parser.parse_args()
    series, spectrum, stats = by_run(args.series), by_run(args.spectrum), by_run(args.stats)
    axial = by_run(args.axial) if args.axial else {}
    axial = {k: v for k, v in axial.items() if v}
    if axial:
        fig, (a, b, c, d) = plt.subplots(4, 1, figsize=(7.5, 10.5))
    else:
        fig, (a, b, c) = plt.subplots(3, 1, figsize=(7.5, 8.0))
    weight = math.nan
    window = None
    for label, rows in series.items():
        t = [num(r["time_s"]) for r in rows]
        s = {r["quantity"]: r for r in stats.get(label, [])}
        dp_stats = s.get("bed_pressure_drop")
        text = label
        if dp_stats:
            weight = num(dp_stats["bed_weight_per_area_pa"])
            window = (num(dp_stats["time_from_s"]), num(dp_stats["time_to_s"]))
            text += f": {num(dp_stats['mean']):.0f} (SE {num(dp_stats.get('mean_se', 'nan')):.1f}), std {num(dp_stats['std']):.0f} Pa"
            f = num(dp_stats["dominant_frequency_hz"])
            if not math.isnan(f):
                text += f", {f:.2f} Hz"
        a.plot(t, [num(r["bed_pressure_drop_pa"]) for r in rows], lw=0.6, label=text)
        b.plot(t, [num(r["bed_height_m"]) for r in rows], lw=0.6, label=label)
    for label, rows in spectrum.items():
        c.plot([num(r["frequency_hz"]) for r in rows], [num(r["power_normalised"]) for r in rows], lw=0.8, label=label)
    if not math.isnan(weight):
        a.axhline(weight, color="k", ls="--", lw=0.8, label=f"bed weight / area {weight:.0f} Pa")
    if window:
        for ax in (a, b):
            ax.axvspan(window[0], window[1], color="0.9", zorder=0)
    for label, rows in axial.items():
        z = [num(r["z_m"]) for r in rows]
        f = [num(r["solids_fraction"]) for r in rows]
        e = [num(r["standard_error"]) for r in rows]
        line, = d.plot(z, f, lw=1.0, label=label)
        if any(not math.isnan(x) for x in e):
            d.fill_between(z, [v - 2 * x for v, x in zip(f, e)], [v + 2 * x for v, x in zip(f, e)],
                           color=line.get_color(), alpha=0.2, lw=0)
    if axial:
        d.set_xlabel("z (m)")
        d.set_ylabel("solids fraction (layer mean)")
        top = max(num(r["z_m"]) for rows in axial.values() for r in rows)
        d.set_xlim(0, min(top, 0.5))
        d.grid(alpha=0.3)
        d.legend(fontsize=7)
    a.set_ylabel("bed pressure drop (Pa)")
    b.set_ylabel("bed height (m)")
    b.set_xlabel("time (s)")
    c.set_xlabel("frequency (Hz)")
    c.set_ylabel("power (normalised)")
    c.set_xlim(0, args.fmax)
    for ax in (a, b, c):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out, dpi=args.dpi)
    print(f"figure: {args.out}")


if __name__ == "__main__":
    main()
