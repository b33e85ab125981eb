#!/usr/bin/env bash
# End to end on a real Slurm: starts a single-node cluster on this machine (munged,
# slurmctld and slurmd from Debian's slurm-wlm and munge, a generated slurm.conf with
# proctrack/linuxproc and no cgroups, a munge key made for the run, all under one
# temporary folder), submits the job arrays of docs/cluster.md — 4 shards of an
# evaluate and of a compare, each with a dependent merge job, and 4 shards of a
# diagnoser's training scenarios with a dependent training job — waits with a bounded
# timeout, checks that each merged JSON equals the unsharded run's but for wall times
# and that the model is gdmi train's byte for byte, and stops the daemons, whatever
# happened.
#
#   tools/slurm-e2e.sh [--gdmi PATH] [--timeout SECONDS]
#
# Needs: apt-get install -y slurm-wlm munge (the daemons run as the calling user; as
# root on CI). Exit 0 when the merged reports match, 1 when they differ or a job failed,
# 2 when the cluster cannot be started (the reason is printed, with the daemons' logs).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
gdmi=$(command -v gdmi || true)
timeout=600
. tools/flags.sh
take_flags gdmi timeout -- "$@"
[[ ${#rest[@]} -eq 0 ]] || { echo "usage: $0 [--gdmi PATH] [--timeout SECONDS]" >&2; exit 2; }
[[ -x $gdmi ]] || { echo "slurm-e2e: no gdmi on PATH (cargo install --path .) and no --gdmi" >&2; exit 2; }
gdmi=$(realpath "$gdmi")
for tool in munged slurmctld slurmd sbatch squeue sacct scontrol; do
    command -v "$tool" >/dev/null || PATH=$PATH:/usr/sbin
    command -v "$tool" >/dev/null || { echo "slurm-e2e: $tool is missing: apt-get install -y slurm-wlm munge" >&2; exit 2; }
done

work=$(mktemp -d /tmp/gdmi-slurm.XXXXXX)
chmod 755 "$work"
started=$(date +%s)
pids=()
cleanup() {
    local code=$?
    # Jobs first, then the daemons, then the folder: nothing outlives the test.
    if [[ -f $work/slurm.conf ]]; then
        SLURM_CONF=$work/slurm.conf scancel --quiet --user "$(id -un)" 2>/dev/null || true
    fi
    for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
    for pid in "${pids[@]}"; do
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$pid" 2>/dev/null || true
    done
    if [[ $code -ne 0 ]]; then
        for log in "$work"/*.log "$work"/out/*.err; do
            [[ -f $log ]] && { echo "--- $log"; tail -n 30 "$log"; }
        done
    fi
    rm -rf "$work"
    echo "slurm-e2e: $(( $(date +%s) - started )) s, exit $code"
}
trap cleanup EXIT
fail() { echo "slurm-e2e: $*" >&2; exit 2; }

# munge: a key of our own, a socket of our own.
mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/out"
chmod 711 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
socket=$work/munge/munge.socket
munged --force --foreground --key-file="$work/munge/munge.key" --socket="$socket" \
    --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/munged.seed" \
    --log-file="$work/munged.log" >"$work/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do [[ -S $socket ]] && break; sleep 0.1; done
[[ -S $socket ]] || fail "munged did not start"

host=$(hostname -s)
cpus=$(nproc)
memory=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))
user=$(id -un)
# Ports of our own, away from a Slurm the machine may already run.
port=$(( 17000 + RANDOM % 2000 ))
cat >"$work/slurm.conf" <<EOF
ClusterName=gdmi-e2e
SlurmctldHost=$host
SlurmUser=$user
SlurmdUser=$user
SlurmctldPort=$port
SlurmdPort=$(( port + 1 ))
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$host CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=e2e Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=YES
EOF
export SLURM_CONF=$work/slurm.conf
slurmctld -D -i -f "$SLURM_CONF" >"$work/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$work/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 300); do
    state=$(sinfo -h -n "$host" -o %T 2>/dev/null || true)
    [[ $state == idle* ]] && break
    sleep 0.1
done
[[ $state == idle* ]] || fail "the node did not come up (state '${state:-none}')"
echo "slurm-e2e: cluster up ($(( $(date +%s) - started )) s): node $host, $cpus CPUs"

# Waits until the jobs (comma-separated ids) have left the queue, $timeout s at most.
wait_for() {
    local end=$(( $(date +%s) + timeout ))
    while [[ -n $(squeue -h -j "$1" 2>/dev/null) ]]; do
        (( $(date +%s) < end )) || fail "the jobs $1 did not finish within $timeout s"
        sleep 0.5
    done
}

# Submits, in folder DIR, an array of 4 tasks running SHARDS and a job running THEN
# once all of them succeeded (its output in DIR/OUT), and waits for both.
#   array_then DIR NAME SHARDS OUT THEN
array_then() {
    local dir=$1 name=$2 shards=$3 out=$4 then=$5 array after
    array=$(sbatch --parsable --array=0-3 --cpus-per-task=1 --output="$dir/%a.log" \
        --error="$dir/%a.err" --chdir="$dir" --wrap="$shards")
    after=$(sbatch --parsable --dependency=afterok:"$array" --output="$dir/$out" \
        --error="$dir/${out%.*}.err" --chdir="$dir" --wrap="$then")
    echo "slurm-e2e: $name: array job $array (4 shards), job $after after it"
    wait_for "$array,$after"
}

# The run, as docs/cluster.md gives it: an array of shards, then the merge.
spec=$root/specs/arm3.yaml
runs=(
    "evaluate $spec --goals 40 --seed 7"
    "compare $spec --goals 24 --seed 7 --methods gdmi,lm,direct --training-calls 300 --max-calls 300"
)
status=0
for i in "${!runs[@]}"; do
    run=${runs[$i]}
    dir=$work/out/run$i
    mkdir -p "$dir"
    "$gdmi" $run --format json >"$dir/whole.json"
    array_then "$dir" "${run%% *}" \
        "'$gdmi' $run --shard auto/4 --results part-\$SLURM_ARRAY_TASK_ID.jsonl --jobs 1" \
        merged.json "'$gdmi' merge --format json part-0.jsonl part-1.jsonl part-2.jsonl part-3.jsonl"
    files=("$dir"/part-*.jsonl)
    [[ ${#files[@]} -eq 4 ]] || { echo "slurm-e2e: ${#files[@]} shard files, not 4" >&2; status=1; continue; }
    python3 - "$dir/whole.json" "$dir/merged.json" <<'PY' || status=1
import json, sys
def timeless(path):
    v = json.load(open(path))
    v.pop("wall_seconds", None)
    for m in v.get("methods", []):
        m.pop("wall_seconds", None)
    return v
whole, merged = (timeless(p) for p in sys.argv[1:])
if whole != merged:
    sys.exit(f"slurm-e2e: the merged report differs from the unsharded run's")
print(f"slurm-e2e: merged = unsharded ({len(json.dumps(merged))} bytes of JSON)")
PY
done

# A diagnoser trained on training scenarios simulated by an array job: the model file
# equals the one one `gdmi train` writes.
dir=$work/out/train
mkdir -p "$dir"
sed 's/^  scenarios: 9000.*/  scenarios: 400\n  epochs: 15\n  hidden: [32]/' \
    "$root/specs/three_tank_diagnosis.yaml" >"$dir/tank.yaml"
grep -q '^  epochs: 15' "$dir/tank.yaml" || fail "could not write the small diagnosis spec"
"$gdmi" train "$dir/tank.yaml" --seed 2 --out "$dir/whole.model.json" >/dev/null
array_then "$dir" simulate \
    "'$gdmi' simulate tank.yaml --seed 2 --shard auto/4 --out sim-\$SLURM_ARRAY_TASK_ID.jsonl --jobs 1" \
    train.log "'$gdmi' train tank.yaml --seed 2 --dataset sim-0.jsonl sim-1.jsonl sim-2.jsonl sim-3.jsonl --out sharded.model.json"
if cmp -s "$dir/whole.model.json" "$dir/sharded.model.json"; then
    echo "slurm-e2e: the model trained on the shards = gdmi train's ($(wc -c <"$dir/whole.model.json") bytes)"
else
    echo "slurm-e2e: the model trained on the shards differs from gdmi train's" >&2
    status=1
fi
exit $status
