#!/usr/bin/env python3
"""The confidently wrong diagnoses of a threshold-prior evaluation, by why they are wrong.

Reads the spec (its cause ranges), `gdmi evaluate ... --prior threshold --format json`'s
report (the detection limits) and its `--scenario-csv`, and lists the scenarios whose
smallest fault is below `--band` times its limit and whose top candidate, another fault
set than the true one, has a weight above 0.9 (the report's "confidently wrong"). For
each it says whether the true set was weighed at all (a weight of exactly 0: neither
fitted nor screened) or weighed and outweighed. It also counts the confident diagnoses
of the whole run (top weight above 0.9) and how many of them are wrong. Not run by CI.

    gdmi evaluate specs/three_tank_diagnosis.yaml --model M --scenarios 1000 --seed 7 \\
        --prior threshold --format json --scenario-csv target/s.csv > target/r.json
    python3 scripts/confident_wrong.py specs/three_tank_diagnosis.yaml target/r.json target/s.csv
"""
import argparse
import csv
import json

import yaml


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("spec")
    ap.add_argument("report")
    ap.add_argument("scenarios")
    ap.add_argument("--band", type=float, default=2.0, help="below this many limits")
    a = ap.parse_args()
    causes = {}
    for c in yaml.safe_load(open(a.spec))["actions"]:
        lo, hi = c["range"]
        healthy = c.get("healthy", 0.0 if lo <= 0.0 <= hi else min((lo, hi), key=abs))
        causes[c["name"]] = (lo, hi, healthy)
    limits = json.load(open(a.report))["detection_limits"]["fraction_of_range_end"]

    def size(name, v):
        """The fault's size over its limit (the limit of the side it lies on)."""
        lo, hi, healthy = causes[name]
        end, side = (hi, "up") if v > healthy else (lo, "down")
        return abs(v - healthy) / abs(end - healthy) / limits[name][side]

    band = wrong = unweighed = 0
    confident = confident_wrong = 0
    confident_weight = 0.0
    for r in csv.DictReader(open(a.scenarios)):
        if float(r["top_weight"]) > 0.9:
            confident += 1
            confident_weight += float(r["top_weight"])
            confident_wrong += r["top"] != r["faults"]
        faulty = [n for n in causes if float(r[n]) != causes[n][2]]
        if not faulty or min(size(n, float(r[n])) for n in faulty) >= a.band:
            continue
        band += 1
        if float(r["top_weight"]) > 0.9 and r["top"] != r["faults"]:
            wrong += 1
            weight = float(r["true_weight"])
            unweighed += weight == 0.0
            sizes = ", ".join(f"{n} {size(n, float(r[n])):.2f}x" for n in faulty)
            print(f"scenario {r['scenario']}: {sizes}; top {r['top'] or 'healthy'} "
                  f"{float(r['top_weight']):.3f}, true set {weight:.4f}")
    right = 100 * (1 - confident_wrong / max(confident, 1))
    print(f"all {confident} diagnoses with a top weight above 0.9: {confident_wrong} wrong "
          f"({right:.1f} % right at a mean weight of "
          f"{confident_weight / max(confident, 1):.3f}), {wrong} of them in the band")
    print(f"{band} scenarios below {a.band}x; {wrong} confidently wrong "
          f"({100 * wrong / max(band, 1):.1f} %): {unweighed} with the true set unweighed, "
          f"{wrong - unweighed} outweighed")


if __name__ == "__main__":
    main()
