#!/usr/bin/python3
"""Whether a run's within-run standard errors hold (issue 14, docs/study.md): the scatter of a
profile's means over consecutive windows of one run against their batch-means standard errors.
Per quantity and height, the median over the x cells of sd(window means) / mean(SE); about 1 when
the errors hold (with three windows the ratio itself is uncertain by about +-50 %).

  for w in "8.25 11.5" "11.5 14.75" "14.75 18"; do set -- $w
    build/fluidbed analyze results/lift_study/none_s2017 --from $1 --to $2 --no-plots --out /tmp/w_$1; done
  /usr/bin/python3 scripts/study/window_scatter.py /tmp/w_8.25 /tmp/w_11.5 /tmp/w_14.75
"""
import csv
import statistics as st
import sys

if len(sys.argv) < 3:
    sys.exit(__doc__)
runs = sys.argv[1:]
# Each window's profiles, read once: (height, x index) -> row.
windows = [{(round(float(r["height_m"]), 6), int(r["x_index"])): r for r in csv.DictReader(open(d + "/profiles.csv"))}
           for d in runs]
for q, se in [("v_z_m_s", "v_z_se_m_s"), ("eps_f", "eps_f_se"), ("uz2_minus_third", "uz2_se")]:
    for z in [0.075, 0.155]:
        ratios = []
        for x in range(10):
            cells = [w[(z, x)] for w in windows if (z, x) in w]
            vals = [float(r[q]) for r in cells]
            ses = [float(r[se]) for r in cells]
            if len(vals) == len(runs) and all(s == s and s > 0 for s in ses):
                ratios.append(st.stdev(vals) / st.mean(ses))
        if ratios:
            print(f"{q:16s} {z}: median sd/SE {st.median(ratios):.2f} over {len(ratios)} cells")
