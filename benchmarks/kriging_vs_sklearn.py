#!/usr/bin/python3
"""Kriging cross-check (issue 5): gearopt's ordinary Kriging against scikit-learn's
GaussianProcessRegressor on the same STE training and test sets (50, 100, 200, 400 points).

Runs build/release/bench_kriging_data OUT (seeded random designs of paper case D, exact STE p-p, and
gearopt's RMSE and fit times), then fits sklearn with the same model class: constant x anisotropic
Matern(nu = 2.5) on inputs scaled to [0, 1]^8, a small white-noise term, normalised targets, 3 restarts.
Usage (from the repository root): /usr/bin/python3 benchmarks/kriging_vs_sklearn.py [OUT]
Debian's /usr/bin/python3 is used on purpose: python3-sklearn is installed for it.
"""
import csv
import os
import subprocess
import sys
import tempfile
import time
import warnings

import numpy as np
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import ConstantKernel, Matern, WhiteKernel


def read(path):
    rows = list(csv.reader(open(path)))[1:]
    a = np.array([[float(v) for v in r] for r in rows])
    return a[:, :8], a[:, 8]


def main():
    warnings.filterwarnings("ignore", module="sklearn")
    out = sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="kriging-")
    exe = os.path.join("build", "release", "bench_kriging_data")
    subprocess.run([exe, out], check=True, stdout=subprocess.DEVNULL)
    Xtr, ytr = read(os.path.join(out, "train.csv"))
    Xte, yte = read(os.path.join(out, "test.csv"))
    ours = {int(r[0]): (float(r[1]), float(r[2])) for r in list(csv.reader(open(os.path.join(out, "gearopt.csv"))))[1:]}
    print(f"STE p-p of paper case D, 200 test designs (std {yte.std():.4f} um); inputs scaled to [0, 1]^8")
    print("    n   gearopt RMSE [um]  fit [s]   sklearn RMSE [um]  fit [s]")
    for n in (50, 100, 200, 400):
        kernel = ConstantKernel(1.0, (1e-3, 1e3)) * Matern(length_scale=np.full(8, 0.5), length_scale_bounds=(1e-2, 1e2), nu=2.5) \
            + WhiteKernel(1e-6, (1e-10, 1e-1))
        gp = GaussianProcessRegressor(kernel=kernel, normalize_y=True, n_restarts_optimizer=3, random_state=0)
        t0 = time.perf_counter()
        gp.fit(Xtr[:n], ytr[:n])
        fit = time.perf_counter() - t0
        rmse = float(np.sqrt(np.mean((gp.predict(Xte) - yte) ** 2)))
        r, f = ours[n]
        print(f"  {n:3d}   {r:16.4f} {f:8.3f}   {rmse:17.4f} {fit:8.3f}")


if __name__ == "__main__":
    main()
