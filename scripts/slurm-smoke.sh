#!/usr/bin/env bash
# The README's cluster workflow on a real one-node Slurm: starts munged, slurmctld and slurmd with a
# generated configuration, runs the README's lines (between its slurm-smoke markers) as written for
# pt, bdpt and mlt, compares each merged image with a single-process render by `cmp`, then loses one
# pt task, resubmits it as the README says (stopping it part-way by SIGTERM, as a time limit does,
# when it can be caught running, so that the resubmission resumes from its checkpoint) and compares
# again.
#
#   scripts/slurm-smoke.sh [--install] [CAUSTIC_BINARY]
#
# SMOKE_INTEGRATORS (default "pt bdpt mlt") narrows the renders; the lost task is pt's. Settings
# the array job reads from the environment (SPP, MPP, SCENE, SEED) apply to its single
# run too: the test suite passes a smaller scene and budgets. --install lets it install Debian's `slurm-wlm` and `munge` with apt-get when they are missing
# (root only). Without them, or without root, it prints why it skipped and exits 0. The daemons it
# starts run from a temporary folder (their own configuration, state, logs and ports) and are
# stopped at the end; nothing under /etc is changed but what the packages install.
set -euo pipefail
install=0
if [ "${1:-}" = --install ]; then install=1; shift; fi
repo=$(cd "$(dirname "$0")/.." && pwd)
bin=$(realpath "${1:-$repo/target/release/caustic}")
skip() { echo "slurm-smoke: skipped: $*"; exit 0; }

[ "$(id -u)" = 0 ] || skip "not root (slurmd and munged need it)"
need=(sbatch squeue sinfo slurmctld slurmd munged)
missing() { for c in "${need[@]}"; do command -v "$c" > /dev/null || { echo "$c"; return; }; done; }
if [ -n "$(missing)" ]; then
    [ $install = 1 ] || skip "slurm-wlm and munge are not installed ($(missing) not found); run with --install to install them"
    command -v apt-get > /dev/null || skip "no apt-get to install slurm-wlm and munge with"
    echo "slurm-smoke: installing slurm-wlm and munge"
    t0=$(date +%s)
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q slurm-wlm munge > /tmp/slurm-smoke-apt.log 2>&1 ||
        { tail -20 /tmp/slurm-smoke-apt.log; echo "slurm-smoke: apt-get install failed"; exit 1; }
    echo "slurm-smoke: installed in $(($(date +%s) - t0)) s: $(dpkg-query -W -f '${Package} ${Version}, ' slurm-wlm munge)"
fi
[ -x "$bin" ] || { echo "slurm-smoke: no caustic binary at $bin (cargo build --release)"; exit 1; }

# One smoke run at a time on a machine.
exec 9> /tmp/caustic-slurm-smoke.lock
flock 9
tmp=$(mktemp -d /tmp/caustic-slurm-smoke.XXXXXX)
pids=()
cleanup() {
    for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
    for f in "$tmp"/slurmd.pid "$tmp"/slurmctld.pid; do [ -f "$f" ] && kill "$(cat "$f")" 2> /dev/null || true; done
    sleep 1
    rm -rf "$tmp"
}
trap cleanup EXIT

# munge: its key comes with the package; start munged unless one answers already.
if ! munge -n 2> /dev/null | unmunge > /dev/null 2>&1; then
    mkdir -p /run/munge && chown munge:munge /run/munge 2> /dev/null || true
    [ -f /etc/munge/munge.key ] || { mungekey --create 2> /dev/null || create-munge-key -f; chown munge:munge /etc/munge/munge.key; }
    runuser -u munge -- munged --pid-file=/run/munge/smoke-munged.pid
    pids+=("$(cat /run/munge/smoke-munged.pid)")
fi
munge -n | unmunge > /dev/null || { echo "slurm-smoke: munge does not work"; exit 1; }

host=$(hostname -s)
cpus=$(nproc)
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/work"
export SLURM_CONF=$tmp/slurm.conf
cat > "$SLURM_CONF" << EOF
ClusterName=smoke
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=smoke Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do
    state=$(sinfo -h -N -o %T 2> /dev/null || true)
    case $state in idle*) break ;; esac
    sleep 1
done
echo "slurm-smoke: $(sinfo --version), node $host with $cpus CPUs: ${state:-no answer}"
case $state in idle*) ;; *)
    tail -5 "$tmp/slurmctld.log" "$tmp/slurmd.log"
    echo "slurm-smoke: the node did not come up"
    exit 1
    ;;
esac

# The README's lines, as written.
lines=$(sed -n '/<!-- slurm-smoke:begin/,/<!-- slurm-smoke:end/p' "$repo/README.md" | sed '/^```/d;/^<!--/d')
echo "slurm-smoke: the README's lines:"
echo "$lines" | sed 's/^/    /'
mkdir -p "$tmp/bin"
ln -s "$bin" "$tmp/bin/caustic"
export PATH=$tmp/bin:$PATH
status=0
for integrator in ${SMOKE_INTEGRATORS:-pt bdpt mlt}; do
    work=$tmp/work/$integrator
    mkdir -p "$work"
    ln -s "$repo/examples" "$repo/scenes" "$work/"
    cd "$work"
    t0=$(date +%s)
    INTEGRATOR=$integrator bash -euo pipefail -c "$lines" > run.log 2>&1 || { cat run.log caustic-*.out 2> /dev/null; status=1; continue; }
    # The single-process render with the array job's settings (its defaults, or the environment's).
    eval "$(grep -E '^(SCENE|SPP|MPP|SEED)=' examples/cluster/slurm-array.sh | sed 's/ *#.*//')"
    if [ $integrator = mlt ]; then budget=(--mutations-per-pixel "$MPP"); else budget=(--spp "$SPP"); fi
    caustic render "$SCENE" --integrator $integrator "${budget[@]}" --seed "$SEED" --quiet -o single.exr > single.log 2>&1
    merged=$(grep -o 'merged .*' run.log)
    if cmp image.exr single.exr; then
        echo "slurm-smoke: $integrator: $merged in $(($(date +%s) - t0)) s; cmp image.exr single.exr: identical"
    else
        echo "slurm-smoke: $integrator: the merged image differs from the single run"
        status=1
    fi
done

# A failed task, continued as the README says: task 2 of the pt render is lost, resubmitted alone.
if [[ " ${SMOKE_INTEGRATORS:-pt bdpt mlt} " == *" pt "* ]] && [ -f "$tmp/work/pt/single.exr" ]; then
    cd "$tmp/work/pt"
    rm -f parts/part-2.exr parts/part-2.passes.ron parts/part-2.sums image.exr
    if caustic merge parts/ -o image.exr > refused.log 2>&1; then
        echo "slurm-smoke: a set without shard 2 was merged"
        status=1
    else
        echo "slurm-smoke: without shard 2: $(grep -o 'error: .*' refused.log)"
    fi
    # Resubmitted, and stopped part-way by SIGTERM (what Slurm's time limit sends) when it can be
    # caught running: the task then leaves its checkpoint, and submitting it again resumes it.
    job=$(sbatch --parsable --array=2 examples/cluster/slurm-array.sh)
    for _ in $(seq 200); do
        [ -n "$(squeue -h -j "$job" -t R -o %i 2> /dev/null)" ] && break
        [ -z "$(squeue -h -j "$job" -o %i 2> /dev/null)" ] && break
        sleep 0.05
    done
    sleep 1.5
    scancel --batch --signal=TERM "$job" 2> /dev/null || true
    for _ in $(seq 600); do [ -z "$(squeue -h -j "$job" -o %i 2> /dev/null)" ] && break; sleep 0.1; done
    if [ -f parts/part-2.ckpt ]; then
        echo "slurm-smoke: pt: task 2 stopped by SIGTERM: $(grep -ho 'interrupted: completed [0-9]* spp' caustic-"${job}"_2.out || echo 'checkpoint written')"
        sbatch --wait --array=2 examples/cluster/slurm-array.sh > resubmit.log
        how="stopped by SIGTERM and resubmitted with 'sbatch --array=2' (resumed from its checkpoint)"
    elif grep -q 'interrupted' caustic-"${job}"_2.out 2> /dev/null; then
        echo "slurm-smoke: pt: task 2 stopped by SIGTERM before its first pass finished (nothing to checkpoint: $(grep -ho 'no sample completed[^,]*' caustic-"${job}"_2.out)); resubmitting it from scratch"
        sbatch --wait --array=2 examples/cluster/slurm-array.sh > resubmit.log
        how="resubmitted with 'sbatch --array=2' after SIGTERM"
    else
        echo "slurm-smoke: pt: task 2 finished before SIGTERM reached it ($(tail -n 3 caustic-"${job}"_2.out | tr '\n' ' ')); resubmitting it from scratch"
        sbatch --wait --array=2 examples/cluster/slurm-array.sh > resubmit.log
        how="resubmitted with 'sbatch --array=2'"
    fi
    caustic merge parts/ -o image.exr > merge2.log 2>&1
    if cmp image.exr single.exr; then
        echo "slurm-smoke: pt: task 2 $how, merged again: identical to the single run"
    else
        echo "slurm-smoke: pt: after resubmitting task 2 the merge differs"
        status=1
    fi
else
    echo "slurm-smoke: the lost-task check needs the pt render, which did not run or did not finish"
fi
cd /
[ $status = 0 ] && echo "slurm-smoke: passed" || echo "slurm-smoke: FAILED"
exit $status
