#!/usr/bin/env bash
# Per-call cost of a method, in instructions (valgrind's callgrind): repeatable whatever
# else the machine does, unlike wall time on a shared 2-core VM. Runs
# `gdmi evaluate SPEC --goals N --method M --jobs 1` under callgrind with each binary
# given and prints the instructions of the solve phase (gdmi_core::evaluate::evaluate_items,
# inclusive: the goals' runs, without loading the spec or writing the report) per plant
# call. The same seed gives the same goals and calls, so two binaries compare directly.
#
#   tools/per-call-instructions.sh [--spec S] [--goals N] [--method M] BINARY...
set -euo pipefail
spec=specs/arm3.yaml goals=160 method=gdmi-paper
. "$(dirname "$0")/flags.sh"
take_flags spec goals method -- "$@"
set -- "${rest[@]}"
[[ ${1:-} != --* ]] || { echo "unknown flag $1" >&2; exit 2; }
[[ $# -gt 0 ]] || { echo "usage: $0 [--spec S] [--goals N] [--method M] BINARY..." >&2; exit 2; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
printf '%-40s %12s %8s %10s\n' binary instructions calls per_call
for bin in "$@"; do
    valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" "$bin" evaluate "$spec" \
        --goals "$goals" --method "$method" --jobs 1 --format json >"$tmp/out.json" 2>"$tmp/err" \
        || { cat "$tmp/err" >&2; exit 1; }
    callgrind_annotate --inclusive=yes "$tmp/cg.out" >"$tmp/annotated" 2>/dev/null
    ir=$(grep -m1 -E 'gdmi_core::evaluate::evaluate(_items)?( |$)' "$tmp/annotated" | awk '{gsub(",", "", $1); print $1}' || true)
    [[ -n $ir ]] || { echo "$bin: no gdmi_core::evaluate::evaluate_items in callgrind's report" >&2; exit 1; }
    calls=$(python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(round(d['plant_calls']['mean']*d['goals']))" "$tmp/out.json")
    printf '%-40s %12s %8s %10.0f\n' "$bin" "$ir" "$calls" "$(python3 -c "print($ir/$calls)")"
done
