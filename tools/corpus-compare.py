#!/usr/bin/env python3
"""Compares two runs of tools/behaviour-corpus.sh: `tools/corpus-compare.py BEFORE AFTER`.

A file is equivalent when it is identical, when its JSON differs only in the renamed
per-method counters (`perturbations`/`jolts` -> `extras`, same total per object) and the
model path, or when a CSV differs only in its latency columns. Prints the counts and
every file that differs otherwise."""
import json, os, sys, csv, io
b, a = sys.argv[1], sys.argv[2]
def strip(v, counters):
    if isinstance(v, dict):
        if "perturbations" in v or "jolts" in v or "extras" in v:
            tot = 0.0
            for k in ("perturbations", "jolts"):
                x = v.get(k)
                if isinstance(x, dict): x = x.get("mean")
                if isinstance(x, (int, float)): tot += x
            ex = v.get("extras")
            if isinstance(ex, dict):
                for x in ex.values():
                    if isinstance(x, dict): x = x.get("mean")
                    tot += x
            counters.append(round(tot, 9))
        return {k: strip(x, counters) for k, x in v.items() if k not in ("perturbations", "jolts", "extras", "model")}
    if isinstance(v, list):
        return [strip(x, counters) for x in v]
    return v
same, diff = 0, []
for f in sorted(os.listdir(b)):
    pb, pa = os.path.join(b, f), os.path.join(a, f)
    if not os.path.exists(pa):
        diff.append((f, "missing after")); continue
    tb, ta = open(pb).read(), open(pa).read()
    if tb == ta: same += 1; continue
    if f.endswith(".out"):
        try:
            jb = json.loads(tb.rsplit("\n", 2)[0]); ja = json.loads(ta.rsplit("\n", 2)[0])
            cb, ca = [], []
            if strip(jb, cb) == strip(ja, ca) and cb == ca and tb.rsplit("\n",2)[1] == ta.rsplit("\n",2)[1]:
                same += 1; diff.append((f, "renamed counters only")); continue
        except Exception as e:
            pass
    if f.endswith(".csv"):
        rb = list(csv.reader(io.StringIO(tb))); ra = list(csv.reader(io.StringIO(ta)))
        h = rb[0]
        drop = [i for i, c in enumerate(h) if "latency" in c]
        if h == ra[0] and [[c for i, c in enumerate(r) if i not in drop] for r in rb] == [[c for i, c in enumerate(r) if i not in drop] for r in ra]:
            same += 1; diff.append((f, "latency only")); continue
    diff.append((f, "DIFFERS"))
print("identical or equivalent:", same, "of", len(os.listdir(b)))
from collections import Counter
print(Counter(d for _, d in diff))
for f, d in diff:
    if d == "DIFFERS" or d == "missing after": print(d, f)
