#!/usr/bin/env bash
# What sharding costs: the total CPU (user + system, the FMU workers included) of a run
# cut into N shards, each writing its --results file, against the same run unsharded,
# and the fixed start-up cost per shard (a shard of one goal: spec load, the run's goals
# drawn, an FMU unpacked and its worker started).
#   tools/shard-overhead.sh [--shards N] [--gdmi PATH] SPEC GOALS [FLAGS...]
set -euo pipefail
cd "$(dirname "$0")/.."
shards=4 gdmi=target/release/gdmi
. tools/flags.sh
take_flags shards gdmi -- "$@"
set -- "${rest[@]}"
[[ $# -ge 2 ]] || { echo "usage: $0 [--shards N] [--gdmi PATH] SPEC GOALS [FLAGS...]" >&2; exit 2; }
spec=$1 goals=$2; shift 2
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
cpu() { # seconds of CPU of one command
    /usr/bin/time -f "%U %S" -o "$dir/t" "$@" >/dev/null
    awk '{print $1 + $2}' "$dir/t"
}
whole=$(cpu "$gdmi" evaluate "$spec" --goals "$goals" "$@")
sum=0
for i in $(seq 0 $((shards - 1))); do
    c=$(cpu "$gdmi" evaluate "$spec" --goals "$goals" "$@" --shard "$i/$shards" --results "$dir/p$i.jsonl")
    sum=$(awk -v a="$sum" -v b="$c" 'BEGIN {print a + b}')
done
# One shard of one goal: what every shard pays before its work (and its one goal).
start=$(cpu "$gdmi" evaluate "$spec" --goals "$goals" "$@" --shard "0/$goals" --results "$dir/start.jsonl")
merge=$(cpu "$gdmi" merge "$dir"/p*.jsonl)
awk -v w="$whole" -v s="$sum" -v n="$shards" -v st="$start" -v m="$merge" 'BEGIN {
    printf "unsharded           %8.2f s CPU\n", w
    printf "%d shards            %8.2f s CPU (%+.1f %%)\n", n, s, 100 * (s - w) / w
    printf "start-up per shard  %8.3f s CPU (a shard of one goal)\n", st
    printf "%d shards less %d start-ups against unsharded less one: %+.1f %%\n", n, n, 100 * ((s - n * st) - (w - st)) / (w - st)
    printf "merge               %8.3f s CPU\n", m
}'
