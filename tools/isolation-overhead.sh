#!/usr/bin/env bash
# Isolation's cost end to end: `gdmi evaluate` on specs/three_tank_levels.yaml with the
# FMU in process (`isolation: none`) and in worker processes (`isolation: process`),
# in turn, ROUNDS times; prints the wall times and the extra time per rollout (the goal
# draws count as rollouts: goals + plant calls). Builds the release binary and the
# release FMUs (into target/fmus-bench: the tests put debug ones in target/fmus).
#   tools/isolation-overhead.sh [--jobs J] [--goals N] [--rounds R]
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=1 goals=300 rounds=3
. tools/flags.sh
take_flags jobs goals rounds -- "$@"
[[ ${#rest[@]} -eq 0 ]] || { echo "usage: $0 [--jobs J] [--goals N] [--rounds R]" >&2; exit 2; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cargo build --release --quiet
cargo run --release --quiet -p gdmi-fmu-pack -- --out target/fmus-bench --release >/dev/null
fmu="$PWD/target/fmus-bench/three_tank.fmu"
for mode in none process; do
    sed -e "s/^plant:/plant:\n  isolation: $mode/" -e "s#\.\./target/fmus/three_tank.fmu#$fmu#" \
        specs/three_tank_levels.yaml >"$tmp/$mode.yaml"
done
for r in $(seq "$rounds"); do
    for mode in none process; do
        start=$(date +%s.%N)
        target/release/gdmi evaluate "$tmp/$mode.yaml" --goals "$goals" --jobs "$jobs" \
            --method dls --format json >"$tmp/$mode.json"
        end=$(date +%s.%N)
        echo "$mode $(echo "$end - $start" | bc)" >>"$tmp/times"
    done
done
python3 - "$tmp" "$goals" "$jobs" <<'PY'
import json, sys, statistics
tmp, goals, jobs = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
t = {"none": [], "process": []}
for line in open(f"{tmp}/times"):
    mode, s = line.split(); t[mode].append(float(s))
a, b = json.load(open(f"{tmp}/none.json")), json.load(open(f"{tmp}/process.json"))
for d in (a, b):
    d.pop("wall_seconds")
assert a == b, "isolated results differ from in-process ones"
rollouts = goals + round(a["plant_calls"]["mean"] * a["goals"])
for mode in t:
    print(f"{mode:8s} wall s: " + ", ".join(f"{x:.2f}" for x in t[mode]))
d = statistics.median(t["process"]) - statistics.median(t["none"])
print(f"{rollouts} rollouts, --jobs {jobs}: isolation adds {d / rollouts * jobs * 1e6:.0f} µs per rollout per job (median of {len(t['none'])} rounds); results identical")
PY
