#!/usr/bin/env python3
"""Mesh curvature accuracy: our Taubin and quadric estimators against libigl, on the
same analytic meshes, in one table.

    pip install -r bench/requirements.txt
    cmake --build build/native-curv --target curvature_bench
    python3 bench/curvature_accuracy.py [--bench build/native-curv/curvature_bench]
                                        [--sizes 5000,20000,80000] [--out bench/out/curvature]

curvature_bench builds each mesh (sphere, ellipsoid, torus, open cylinder, saddle;
regular, jittered and irregular; three sizes), orients it, runs both of our estimators and writes
the mesh as OBJ with the exact and estimated values per vertex. This script runs
igl.principal_curvature (libigl's quadric fitting, its default radius 5 and k-ring
neighbourhood) on the same OBJ, and measures all three the same way:

  rel. RMS  = sqrt(sum((kmax - kmax*)^2 + (kmin - kmin*)^2) / sum(kmax*^2 + kmin*^2))
              over signed max/min curvatures (absolute RMS where the surface is flat);
  direction = median angle between the estimated and exact lines of kmax, where
              kmax* - kmin* > 0.2 * max(|kmax*|, |kmin*|);
  on open meshes, vertices within 2 edges of the border are left out (flag from the tool).

Sign: ours is k = <c'', n> with outward n (a sphere has k = -1/R); libigl reports a
sphere with outward normals as +1/R, so its values are negated (its minimum becomes our
maximum, with its direction). The script checks that on the first sphere.
Times are process CPU time; libigl's includes its own normal and neighbourhood set-up.
"""
import argparse
import os
import subprocess
import sys
import time

import numpy as np

try:
    import igl
except ImportError:
    sys.exit("libigl is missing: pip install -r bench/requirements.txt")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLEAR_ANISOTROPY = 0.2


def errors(excluded, exact_max, exact_min, exact_dir, kmax, kmin, dmax):
    keep = ~excluded
    num = np.sum((kmax[keep] - exact_max[keep]) ** 2 + (kmin[keep] - exact_min[keep]) ** 2)
    den = np.sum(exact_max[keep] ** 2 + exact_min[keep] ** 2)
    rel = np.sqrt(num / den) if den > 0 else np.sqrt(num / max(1, keep.sum()))
    gap = exact_max - exact_min
    clear = keep & (gap > CLEAR_ANISOTROPY * np.maximum(np.abs(exact_max), np.abs(exact_min))) & (gap > 0)
    if not clear.any():
        return rel, None
    d = dmax[clear] / np.linalg.norm(dmax[clear], axis=1, keepdims=True)
    cos = np.abs(np.sum(d * exact_dir[clear], axis=1))
    ang = np.degrees(np.arccos(np.clip(cos, 0.0, 1.0)))
    # The same median as the C++ tool: the upper one of an even count.
    return rel, np.partition(ang, len(ang) // 2)[len(ang) // 2]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bench", default=os.path.join(ROOT, "build/native-curv/curvature_bench"))
    ap.add_argument("--sizes", default="5000,20000,80000")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench/out/curvature"))
    args = ap.parse_args()

    run = subprocess.run([args.bench, "--sizes", args.sizes, "--out", args.out],
                         check=True, capture_output=True, text=True)
    timing = [line for line in run.stdout.splitlines() if line.startswith("CPU time")]

    header = ("shape", "mesh", "target", "verts", "taubin", "quadric", "libigl",
              "taubin", "quadric", "libigl", "quadric", "libigl")
    sub = ("", "", "", "", "relRMS%", "relRMS%", "relRMS%", "dir.deg", "dir.deg", "dir.deg", "cpu ms", "cpu ms")
    fmt = "{:<9} {:<9} {:>6} {:>6} | {:>8} {:>8} {:>8} | {:>7} {:>7} {:>7} | {:>7} {:>7}"
    print(fmt.format(*header))
    print(fmt.format(*sub))
    checked_sign = False
    with open(os.path.join(args.out, "manifest.tsv")) as manifest:
        for line in manifest:
            name, shape, kind, target, verts, _taubin_ms, quadric_ms = line.split("\t")
            V, F = igl.read_triangle_mesh(os.path.join(args.out, name + ".obj"))
            X = np.loadtxt(os.path.join(args.out, name + ".tsv"))
            t0 = time.process_time()
            pd1, pd2, pv1, pv2 = igl.principal_curvature(V, F.astype(np.int64))[:4]
            igl_ms = 1000.0 * (time.process_time() - t0)
            if shape == "sphere" and not checked_sign:
                assert np.median(pv1 + pv2) > 0, "libigl's sign convention changed"
                checked_sign = True
            excluded = X[:, 0] > 0.5
            exact = (X[:, 1], X[:, 2], X[:, 3:6])
            rows = {
                "taubin": errors(excluded, *exact, X[:, 6], X[:, 7], X[:, 8:11]),
                "quadric": errors(excluded, *exact, X[:, 11], X[:, 12], X[:, 13:16]),
                "libigl": errors(excluded, *exact, -pv2, -pv1, pd2),
            }
            rel = ["%.3f" % (100 * rows[k][0]) for k in ("taubin", "quadric", "libigl")]
            ang = ["-" if rows[k][1] is None else "%.2f" % rows[k][1] for k in ("taubin", "quadric", "libigl")]
            print(fmt.format(shape, kind, target, verts, *rel, *ang, "%.1f" % float(quadric_ms), "%.1f" % igl_ms),
                  flush=True)
    for line in timing:
        print(line)


if __name__ == "__main__":
    main()
