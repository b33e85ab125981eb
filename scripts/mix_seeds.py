#!/usr/bin/env python3
"""Pools `gdmi evaluate --scenarios` runs of several seeds, or lists the single faults one
binary gets right and another names wrong. Not run by CI.

    for s in 1 2 3 4 5 6 7 8 9 10; do
        gdmi evaluate specs/dc_motor_diagnosis.yaml --model M --scenarios 1000 --seed $s \\
            --refine-calls 100 --format json --scenario-csv target/dc-$s.csv > target/dc-$s.json
    done
    python3 scripts/mix_seeds.py pool target/dc-*.json
    python3 scripts/mix_seeds.py lost before/dc-1.csv target/dc-1.csv

`pool` gives the top-1 single (within group) pooled over the single-fault scenarios, the
top-3 double over the double faults and the mean of the seeds' RMSE; `lost` lists each
single fault the first run names right and the second wrong: the true cause and its size,
the second run's top set with the magnitudes of its other causes, and both runs' residual.
"""
import csv
import json
import sys


def pool(paths):
    runs = [json.load(open(p)) for p in paths]

    def pooled(key, count):
        n = sum(r["by_fault_count"][count] for r in runs)
        return sum(r[key] * r["by_fault_count"][count] for r in runs) / n

    rmse = sum(r["rmse_pct"]["overall"] for r in runs) / len(runs)
    print(f"{len(runs)} runs: top-1 single {100 * pooled('top1_single_group', 1):.2f} %, "
          f"top-3 double {100 * pooled('top3_double_group', 2):.2f} %, "
          f"RMSE {rmse:.3f} % (mean of the runs)")


def lost(before, after):
    a = {r["scenario"]: r for r in csv.DictReader(open(before))}
    b = {r["scenario"]: r for r in csv.DictReader(open(after))}
    n = 0
    for k, r in a.items():
        truth = r["faults"]
        if not truth or "+" in truth or r["top"] != truth or b[k]["top"] == truth:
            continue
        n += 1
        others = [c for c in b[k]["top"].split("+") if c and c != truth]
        extra = ", ".join(f"{c} {float(b[k][c + '_top']):.4f}" for c in others)
        print(f"scenario {k}: {truth} {float(r[truth]):.4f}; after {b[k]['top'] or 'healthy'} "
              f"({extra}) {float(b[k]['top_weight']):.3f}; residual "
              f"{float(r['top_residual']):.1f} -> {float(b[k]['top_residual']):.1f}")
    print(f"{n} single faults named right before and wrong after")


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "pool":
        pool(sys.argv[2:])
    elif len(sys.argv) == 4 and sys.argv[1] == "lost":
        lost(sys.argv[2], sys.argv[3])
    else:
        sys.exit(__doc__)
