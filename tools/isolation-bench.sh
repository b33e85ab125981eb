#!/usr/bin/env bash
# Isolation's cost per rollout from the benchmark (benches/isolation.rs): runs the
# three-tank group (in process, isolated, isolated with one job) ROUNDS times and prints
# each run's medians and the overhead of each isolated variant over in process, then the
# median and the largest overhead over the runs. One criterion run on a shared 2-core VM
# drifts by ±20 µs; the runs show the spread.
#   tools/isolation-bench.sh [--rounds R] [--seconds S]
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=5 seconds=10
. tools/flags.sh
take_flags rounds seconds -- "$@"
[[ ${#rest[@]} -eq 0 ]] || { echo "usage: $0 [--rounds R] [--seconds S]" >&2; exit 2; }
out=target/criterion/three_tank_fmu_rollout
results=$(mktemp); trap 'rm -f "$results"' EXIT
for r in $(seq "$rounds"); do
    cargo bench --quiet --bench isolation -- 'three_tank_fmu_rollout/' \
        --measurement-time "$seconds" >/dev/null 2>&1
    python3 - "$out" >>"$results" <<'PY'
import json, sys
out = sys.argv[1]
m = {n: json.load(open(f"{out}/{n}/new/estimates.json"))["median"]["point_estimate"] / 1e3
     for n in ["in_process", "isolated", "isolated_one_job"]}
print(json.dumps(m))
PY
done
python3 - "$results" <<'PY'
import json, sys, statistics
runs = [json.loads(l) for l in open(sys.argv[1])]
print(f"{'run':>4} {'in process':>11} {'isolated':>9} {'+':>6} {'one job':>8} {'+':>6}   (median µs per rollout)")
over = {"isolated": [], "isolated_one_job": []}
for i, m in enumerate(runs, 1):
    for k in over:
        over[k].append(m[k] - m["in_process"])
    print(f"{i:>4} {m['in_process']:>11.1f} {m['isolated']:>9.1f} {over['isolated'][-1]:>+6.1f} "
          f"{m['isolated_one_job']:>8.1f} {over['isolated_one_job'][-1]:>+6.1f}")
for k, v in over.items():
    print(f"{k}: overhead median {statistics.median(v):+.1f} µs, largest {max(v):+.1f} µs over {len(v)} runs")
PY
