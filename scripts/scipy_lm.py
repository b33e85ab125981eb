#!/usr/bin/env python3
"""SciPy's least_squares(method="lm") — MINPACK's lmdif — on the goals of a planar arm
that `gdmi compare --csv` wrote, counted as gdmi counts plant calls: every evaluation is
a call (the finite-difference probes included), a goal is reached at the first call whose
outcome is within the tolerance on every coordinate, and a descent that stops short
restarts from a uniformly random posture, within a cap of calls per goal.

    gdmi compare specs/arm3.yaml --goals 500 --seed 7 --methods lm --csv target/arm3.csv
    python3 scripts/scipy_lm.py target/arm3.csv --links 1.0 0.8 0.6 --seed 1

Prints the success rate and the calls' median and p90 (gdmi's median: the lower middle
interpolated, as `gdmi_core::stats::quantile`). MINPACK needs at least as many
residuals as variables: the residual is padded with zeros (which changes no step).
Needs numpy and scipy.
"""
import argparse
import csv
import math

import numpy as np
from scipy.optimize import least_squares


class Reached(Exception):
    pass


def forward(links, q):
    x = y = phi = 0.0
    for l, a in zip(links, q):
        phi += a
        x += l * math.cos(phi)
        y += l * math.sin(phi)
    return x, y


def solve(links, goal, tol, cap, rng, x_scale):
    n = len(links)
    calls = 0

    def residual(q):
        nonlocal calls
        calls += 1
        if calls > cap:
            raise Reached()
        x, y = forward(links, q)
        r = [(x - goal[0]) / tol, (y - goal[1]) / tol]
        if abs(r[0]) <= 1.0 and abs(r[1]) <= 1.0:
            raise Reached()
        return np.array(r + [0.0] * max(0, n - 2))

    while True:
        q0 = rng.uniform(-math.pi, math.pi, n)
        try:
            least_squares(residual, q0, method="lm", x_scale=x_scale)
        except Reached:
            return calls <= cap, min(calls, cap)


def quantile(values, q):
    """Linear interpolation between the order statistics, as gdmi's quantiles."""
    v = sorted(values)
    pos = q * (len(v) - 1)
    i = int(math.floor(pos))
    return v[i] if i + 1 >= len(v) else v[i] + (pos - i) * (v[i + 1] - v[i])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("csv", help="gdmi compare --csv output (goal, x, y columns)")
    ap.add_argument("--links", type=float, nargs="+", default=[1.0, 0.8, 0.6])
    ap.add_argument("--tolerance", type=float, default=0.024)
    ap.add_argument("--cap", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--x-scale", default="jac", help="SciPy's x_scale: jac (MINPACK's mode 1) or 1")
    args = ap.parse_args()
    x_scale = "jac" if args.x_scale == "jac" else float(args.x_scale)
    goals = {}
    with open(args.csv) as f:
        for row in csv.DictReader(f):
            goals.setdefault(int(row["goal"]), (float(row["x"]), float(row["y"])))
    rng = np.random.default_rng(args.seed)
    results = [solve(args.links, goals[k], args.tolerance, args.cap, rng, x_scale) for k in sorted(goals)]
    reached = [c for ok, c in results if ok]
    print(
        f"{len(goals)} goals: success {100.0 * len(reached) / len(goals):.1f} %, "
        f"calls median {quantile(reached, 0.5)}, p90 {quantile(reached, 0.9)}"
    )


if __name__ == "__main__":
    main()
