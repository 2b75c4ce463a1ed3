#!/usr/bin/python3
"""Where the AP thorax push goes: reads the per-hexahedron CSV of
`build/tests/models/thorax_ap_study --element-work FILE` (columns element, part, x_m, y_m, z_m:
centroid at the push's start, frame T of docs/torso-model.md; work_J: the push's stress work;
ux_m, uy_m, uz_m: the centroid's displacement to the 25.4 mm stroke) and prints
  1. the work per part (hexahedra only: shells such as the skin and the cortices are not in it),
  2. the work per 50 mm height band, all parts and the subcutaneous tissue alone,
  3. a map of the work (mJ) in the hub's height band (z 0.37-0.54 m): rows x (20 mm), columns y (40 mm),
  4. the x displacement (mm) along AP columns through the load axis: skin to back.
Usage: /usr/bin/python3 scripts/ap_work_map.py FILE [--columns y,z ...]"""
import collections
import csv
import sys

import numpy as np

FLESH = "subcutaneous_fat_muscle"


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    rows = list(csv.DictReader(open(sys.argv[1])))
    part = np.array([r["part"] for r in rows])
    x, y, z, w = (np.array([float(r[k]) for r in rows]) for k in ("x_m", "y_m", "z_m", "work_J"))
    ux = np.array([float(r["ux_m"]) for r in rows])
    fl = part == FLESH
    tot = collections.Counter()
    for p, wi in zip(part, w):
        tot[p] += wi
    print(f"hexahedra: work {w.sum():.3f} J; subcutaneous tissue {w[fl].sum():.3f} J; "
          f"rib cores {sum(v for p, v in tot.items() if p.startswith('rib_')):.3f} J; "
          f"costal cartilage {sum(v for p, v in tot.items() if p.startswith('costal_cartilage')):.3f} J")
    print("parts (J): " + ", ".join(f"{p} {v:.3f}" for p, v in tot.most_common(12)))
    print("height bands (z m): work of all hexahedra / of the subcutaneous tissue (J)")
    for lo in np.arange(-0.10, 0.70, 0.05):
        s = (z >= lo) & (z < lo + 0.05)
        if w[s].sum() > 0.001:
            print(f"  {lo:5.2f}-{lo + 0.05:4.2f}: {w[s].sum():.3f} / {w[s & fl].sum():.3f}")
    band = (z > 0.37) & (z < 0.54)
    ys = np.arange(-0.20, 0.20, 0.04)
    for title, sel in (("subcutaneous tissue", fl), ("all hexahedra", np.ones_like(fl))):
        print(f"work (mJ) of the {title} in z 0.37-0.54 m: rows x from (m, anterior first), columns y from (m)")
        print("       " + " ".join(f"{v:6.2f}" for v in ys))
        for xi in np.arange(0.16, -0.18, -0.02):
            s = band & sel & (x >= xi) & (x < xi + 0.02)
            print(f" {xi:5.2f} " + " ".join(f"{1e3 * w[s & (y >= yj) & (y < yj + 0.04)].sum():6.0f}" for yj in ys))
    cols = [tuple(float(v) for v in a.split(",")) for a in sys.argv[3:]] if "--columns" in sys.argv else [(0.005, 0.415), (0.005, 0.455)]
    for yc, zc in cols:
        s = (np.abs(y - yc) < 0.006) & (np.abs(z - zc) < 0.006)
        print(f"AP column y {yc} z {zc} (anterior first): part, x mm, ux mm, work mJ")
        for i in np.argsort(-x[s]):
            j = np.flatnonzero(s)[i]
            print(f"  {part[j]:26s} {1e3 * x[j]:7.1f} {1e3 * ux[j]:7.2f} {1e3 * w[j]:7.2f}")


if __name__ == "__main__":
    main()
