#!/usr/bin/env python3
"""Adds white sensor noise to a recorded trace, as a real sensor would read the run.

usage: sensor_noise.py TRACE.csv OUT.csv --sigma S [--seed N] [--columns y1,y2,...]

TRACE.csv is in FMPy's CSV layout ("time","y1",...; as `gdmi fmu simulate` writes it).
Every sample of every column but time (or of --columns) gets independent Gaussian noise
of standard deviation S, in the column's unit. Plain Python, no dependencies.
"""
import argparse
import csv
import random


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("trace")
    p.add_argument("out")
    p.add_argument("--sigma", type=float, required=True)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--columns", default=None)
    a = p.parse_args()
    rng = random.Random(a.seed)
    with open(a.trace, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    noisy = set(a.columns.split(",")) if a.columns else set(header[1:])
    missing = noisy - set(header)
    if missing:
        raise SystemExit(f"{a.trace}: no column {', '.join(sorted(missing))}")
    with open(a.out, "w", newline="") as f:
        f.write(",".join(f'"{h}"' for h in header) + "\n")
        for row in body:
            cells = [row[0]]
            for name, cell in zip(header[1:], row[1:]):
                x = float(cell)
                if name in noisy:
                    x += rng.gauss(0.0, a.sigma)
                cells.append(repr(x))
            f.write(",".join(cells) + "\n")


if __name__ == "__main__":
    main()
