#!/usr/bin/env bash
# Records the outputs of a fixed corpus of commands (every shipped spec through check,
# solve, evaluate, compare, train, diagnose, evaluate --scenarios and the experiments,
# fixed seeds, JSON) into DIR, wall times stripped, so a refactor can be diffed:
#   tools/behaviour-corpus.sh target/corpus-before   (on the old code)
#   tools/behaviour-corpus.sh target/corpus-after && tools/corpus-compare.py target/corpus-{before,after}
# Needs `cargo build --release` and the packed FMUs in target/fmus.
set -uo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: tools/behaviour-corpus.sh DIR}
gdmi=${GDMI:-target/release/gdmi}
mkdir -p "$out"
run() { # NAME ARGS...
    local name=$1; shift
    "$gdmi" "$@" >"$out/$name.out" 2>"$out/$name.err"
    echo "exit $?" >>"$out/$name.out"
}
tmp=$(mktemp -d)
for spec in specs/*.yaml; do
    s=$(basename "$spec" .yaml)
    run "check-$s" check "$spec"
    case $s in
    *diagnosis*)
        run "scen-$s" evaluate "$spec" --scenarios 30 --seed 3 --refine-calls 40 --format json --scenario-csv "$out/scen-$s.csv"
        run "train-$s" train "$spec" --out "$tmp/$s.model" --seed 5 --format json
        ;;
    *)
        run "solve-$s" solve "$spec" --format json --seed 1
        run "eval-$s" evaluate "$spec" --goals 12 --seed 2 --format json --jobs 2
        run "compare-$s" compare "$spec" --goals 6 --seed 3 --training-calls 300 --format json --jobs 2
        ;;
    esac
done
for m in gdmi-paper gdmi dls direct indirect gdmi-amortized; do
    run "eval-arm3-$m" evaluate specs/arm3.yaml --goals 20 --seed 4 --method "$m" --training-calls 400 --format json
done
run "solve-arm3-keep" solve specs/arm3.yaml --keep-weights --seed 6 --format json --goal 1.0,1.2 --goal -0.5,1.4 --goal 1.0,1.2
run "train-arm3" train specs/arm3.yaml --calls 1500 --seed 7 --out "$tmp/arm3.model" --format json
run "eval-arm3-model" evaluate specs/arm3.yaml --goals 10 --seed 8 --model "$tmp/arm3.model" --format json
run "diag-tt" diagnose specs/three_tank_diagnosis.yaml --model "$tmp/three_tank_diagnosis.model" --symptoms specs/symptoms/three_tank_leak2.yaml --refine-calls 40 --seed 9 --format json
run "diag-dc" diagnose specs/dc_motor_diagnosis.yaml --model "$tmp/dc_motor_diagnosis.model" --symptoms specs/symptoms/dc_motor_bearing_and_speed_sensor.csv --refine-calls 40 --seed 9 --format json
run "exp-aba" experiment aba specs/arm2.yaml --trials 6 --seed 10 --hidden 15,30 --format json --jobs 2
run "exp-aba-gdmi" experiment aba specs/arm2.yaml --trials 6 --seed 10 --hidden 15 --method gdmi --format json --jobs 2
run "exp-hidden" experiment hidden specs/arm3.yaml --trials 6 --seed 11 --format json --jobs 2
run "exp-frozen" experiment frozen specs/arm3.yaml --trials 6 --seed 12 --joint 1 --format json --jobs 2
for b in tests/bad_specs/*.yaml; do
    run "bad-$(basename "$b" .yaml)" check "$b"
done
rm -rf "$tmp"
# Wall times and latencies differ run to run: strip them.
python3 - "$out" <<'PY'
import json, os, re, sys
d = sys.argv[1]
timed = re.compile(r"(wall|latenc|seconds|elapsed|duration|_ms$|_s$|time_)", re.I)
def strip(v):
    if isinstance(v, dict):
        return {k: ("<t>" if timed.search(k) else strip(x)) for k, x in v.items()}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v
for f in sorted(os.listdir(d)):
    p = os.path.join(d, f)
    if not f.endswith(".out"):
        continue
    lines = open(p).read().splitlines()
    try:
        body = json.loads("\n".join(lines[:-1]))
        text = json.dumps(strip(body), indent=1, sort_keys=True) + "\n" + lines[-1] + "\n"
    except Exception:
        text = re.sub(r"\d+(\.\d+)?\s*(ms|s)\b", "<t>", "\n".join(lines)) + "\n"
    open(p, "w").write(text)
PY
