#!/usr/bin/python3
"""Write RUN_DIR/snapshots.h5 (docs/file-formats.md) for a synthetic surface layer: a triangular
lattice of 2 mm and 2.9 mm spheres over 60-143 mm, a 50/50 mixture except in the band
|r - R_c| < dr(t)/2, where dr/R_o = A0 (1 - exp(-(t - td)/t0)), which holds only large ones.
For trying `demix image render` and the comparison figure without a DEM run.

    /usr/bin/python3 python/demix_figures/synthetic_run.py RUN_DIR [--A0 0.1 --t0 8 --td 5]
"""
import argparse
import os

import h5py
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--A0", type=float, default=0.1)
    ap.add_argument("--t0", type=float, default=8.0)
    ap.add_argument("--td", type=float, default=5.0)
    ap.add_argument("--band-center", type=float, default=115.6)
    ap.add_argument("--frames", type=int, default=45)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    ia, ib = np.meshgrid(np.arange(-50, 51), np.arange(-60, 61))
    x = 3.0 * (ia + 0.5 * ib)
    y = 3.0 * np.sqrt(3.0) / 2.0 * ib
    r = np.hypot(x, y)
    keep = (r >= 60.0) & (r <= 143.0)
    x, y, r = x[keep], y[keep], r[keep]
    n = x.size
    os.makedirs(a.run_dir, exist_ok=True)
    with h5py.File(os.path.join(a.run_dir, "snapshots.h5"), "w") as f:
        f.attrs["format"] = "demix-snapshots"
        f.attrs["version"] = np.int32(1)
        f.create_dataset("species_names", data=np.array(["small", "large"], dtype=h5py.string_dtype()))
        for i in range(a.frames):
            t = float(i)
            dr = a.A0 * (1.0 - np.exp(-(t - a.td) / a.t0)) * 145.0 if t > a.td else 0.0
            large = (np.abs(r - a.band_center) < 0.5 * dr) | (rng.random(n) < 0.5)
            g = f.create_group(f"frames/{i:06d}")
            g.attrs["time"] = t
            g.attrs["step"] = np.int64(round(t / 1e-5))
            pos = np.stack([x, y, np.where(large, 0.3, 0.0)], axis=1) * 1e-3
            opts = dict(compression="gzip", chunks=True)
            g.create_dataset("id", data=np.arange(n, dtype=np.int64), **opts)
            g.create_dataset("species", data=large.astype(np.int32), **opts)
            g.create_dataset("radius", data=np.where(large, 1.45e-3, 1.0e-3), **opts)
            g.create_dataset("position", data=pos, **opts)
            g.create_dataset("velocity", data=np.zeros((n, 3)), **opts)
            g.create_dataset("omega", data=np.zeros((n, 3)), **opts)
            g.create_dataset("motion", data=np.full(n, -1, dtype=np.int32), **opts)


if __name__ == "__main__":
    main()
