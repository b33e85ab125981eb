#!/usr/bin/env bash
# The fault table of issue 15: `gdmi evaluate` over 20 goals with --jobs 2 on the tests'
# fault plant (plants/fault-plant), for each fault on call 1, call 5 and every call (a
# start fault at start 1, start 2 and every start): the exit code, the goals reported,
# those `plant_failed`, and the processes and temporary files left 0.3 s after exit.
# Builds the release gdmi and the fault plant first. tests/plant_faults.rs asserts the
# same runs.
#   tools/fault-table.sh
set -uo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet --bin gdmi || exit 2
cargo build --quiet -p gdmi-fault-plant --target-dir target/fmu-build || exit 2
gdmi=$PWD/target/release/gdmi
plant=$PWD/target/fmu-build/debug/gdmi-fault-plant
echo "| fault | when | exit | goals reported | plant_failed | left behind |"
echo "|---|---|---|---|---|---|"
for mode in segfault abort exit0 hang garbage die-at-start hang-at-start; do
    for when in "--on 1" "--on 5" "--from 1"; do
        case $mode in
            die-at-start) [[ $when == "--on 5" ]] && when="--on 2" ;;
            hang-at-start) [[ $when == "--from 1" ]] || continue ;;
        esac
        d=$(mktemp -d)
        mkdir "$d/tmp"
        timeout=20 startup=30
        [[ $mode == hang ]] && timeout=1
        [[ $mode == hang-at-start ]] && startup=2
        # shellcheck disable=SC2086
        command=$(python3 -c 'import json, sys; print(json.dumps(sys.argv[1:]))' \
            "$plant" --fault "$mode" $when --count "$d/events")
        cat >"$d/faulty.yaml" <<YAML
plant:
  kind: command
  command: $command
  timeout: $timeout
  startup_timeout: $startup
actions:
  - {name: u1, range: [-1, 1]}
  - {name: u2, range: [-1, 1]}
goal:
  - {name: y1, range: [-1, 1], tolerance: 0.01}
  - {name: y2, range: [-1, 1], tolerance: 0.01}
solver:
  method: dls
  max_calls: 40
  seed: 3
evaluation:
  goals: 20
  sample: {kind: box}
YAML
        TMPDIR=$d/tmp "$gdmi" evaluate --jobs 2 --format json "$d/faulty.yaml" \
            >"$d/out.json" 2>"$d/err.txt"
        code=$?
        sleep 0.3
        left=$(pgrep -f "$d/events" | wc -l)
        files=$(find "$d/tmp" -mindepth 1 | wc -l)
        counts=$(python3 - "$d/out.json" <<'PY'
import json, sys
try:
    r = json.load(open(sys.argv[1]))["results"]
    print(len(r), sum(1 for x in r if x["status"] == "plant_failed"))
except Exception:
    print("- -")
PY
)
        read -r n failed <<<"$counts"
        echo "| $mode | ${when#--} | $code | $n | $failed | $left processes, $files temporary files |"
        rm -rf "$d"
    done
done
