#!/usr/bin/python3
"""Quick-look side view (x-z) of one snapshot, from the CSVs `fluidbed plot` writes: each particle
drawn as its shaft projected on the x-z plane, coloured by v_z or by the angle between its axis and
the vertical, beside the y-averaged gas void fraction (bubbles show as light regions).

Usage: /usr/bin/python3 scripts/plot_snapshot.py --particles P.csv --gas G.csv --out FILE.png
                                                 [--color vz|orientation] [--title TEXT]
Normally called by `fluidbed plot SNAPSHOT.h5`.
"""
import argparse
import csv
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402


def read(path):
    meta = {}
    with open(path, newline="") as f:
        lines = [line for line in f]
    body = []
    for line in lines:
        if line.startswith("#"):
            for item in line[1:].split():
                key, _, value = item.partition("=")
                meta[key] = float(value)
        else:
            body.append(line)
    return meta, list(csv.DictReader(body))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--particles", required=True)
    parser.add_argument("--gas", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--color", choices=["vz", "orientation"], default="vz")
    parser.add_argument("--title", default="")
    parser.add_argument("--dpi", type=int, default=130)
    args = parser.parse_args()
    pmeta, particles = read(args.particles)
    gmeta, gas = read(args.gas)
    lx, lz = pmeta.get("box_x_m", 0.0), pmeta.get("box_z_m", 0.0)
    half = 0.5 * pmeta.get("shaft_length_m", 0.0)
    width_m = 2.0 * pmeta.get("radius_m", 0.0)
    x = np.array([float(p["x"]) for p in particles])
    z = np.array([float(p["z"]) for p in particles])
    ux = np.array([float(p["ux"]) for p in particles])
    uz = np.array([float(p["uz"]) for p in particles])
    vz = np.array([float(p["vz"]) for p in particles])
    top = max(float(z.max()) + 0.05 if len(z) else lz, 0.05)
    zmax = min(lz, top) if lz > 0 else top
    if lx <= 0:
        lx = float(x.max()) if len(x) else 1.0
    panels = 2 if gas else 1
    height_in = 7.0
    fig, axes = plt.subplots(1, panels, figsize=(panels * max(2.5, height_in * lx / zmax) + 1.5, height_in),
                             squeeze=False)
    ax = axes[0][0]
    segments = np.stack([np.stack([x - half * ux, z - half * uz], 1), np.stack([x + half * ux, z + half * uz], 1)], 1)
    if args.color == "vz":
        limit = max(float(np.percentile(np.abs(vz), 98)) if len(vz) else 1.0, 1e-6)
        values, cmap, norm, label = vz, "coolwarm", plt.Normalize(-limit, limit), r"$v_z$ (m/s)"
    else:
        values = np.degrees(np.arccos(np.clip(np.abs(uz), 0.0, 1.0)))
        cmap, norm, label = "viridis", plt.Normalize(0.0, 90.0), "angle of axis to vertical (deg)"
    lines = LineCollection(segments, array=values, cmap=cmap, norm=norm, linewidths=1.0,
                           capstyle="round", alpha=0.85)
    ax.add_collection(lines)
    ax.set_xlim(0, lx)
    ax.set_ylim(0, zmax)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_title(f"{len(particles)} particles", fontsize=9)
    fig.colorbar(lines, ax=ax, label=label, shrink=0.8)
    if gas:
        g = axes[0][1]
        i = np.array([int(r["i"]) for r in gas])
        k = np.array([int(r["k"]) for r in gas])
        eps = np.full((k.max() + 1, i.max() + 1), math.nan)
        eps[k, i] = [float(r["eps_f_mean_y"]) for r in gas]
        dx, dz = float(gas[0]["dx_m"]), float(gas[0]["dz_m"])
        mesh = g.pcolormesh(np.arange(i.max() + 2) * dx, np.arange(k.max() + 2) * dz, eps, cmap="gray", vmin=0.3,
                            vmax=1.0, shading="flat")
        g.set_xlim(0, lx)
        g.set_ylim(0, zmax)
        g.set_aspect("equal")
        g.set_xlabel("x (m)")
        g.set_title("eps_f, mean over y", fontsize=9)
        fig.colorbar(mesh, ax=g, label=r"$\varepsilon_f$", shrink=0.8)
    fig.suptitle(f"{args.title}  t = {gmeta.get('time_s', math.nan):.4g} s", fontsize=10)
    fig.tight_layout()
    # Now that the layout is fixed, set the line width in points to the rod width on the axes' scale.
    fig.canvas.draw()
    axes_height_pt = ax.get_window_extent().height * 72.0 / fig.dpi
    lines.set_linewidth(max(0.3, width_m * axes_height_pt / zmax))
    fig.savefig(args.out, dpi=args.dpi)
    print(f"figure: {args.out}")


if __name__ == "__main__":
    main()
