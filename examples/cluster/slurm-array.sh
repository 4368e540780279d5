#!/bin/bash
# One render spread over a Slurm array job: task N renders shard N of SHARDS into parts/part-N.exr
# (with parts/part-N.passes.ron or .mlt.ron and parts/part-N.sums beside it). Copy this file, set
# the values below (or pass them in the environment: INTEGRATOR=bdpt sbatch slurm-array.sh), and
# submit from a folder every node sees:
#
#   sbatch --wait slurm-array.sh          # returns when every task is done
#   caustic merge parts/ -o image.exr     # byte for byte the single-process render
#
# A task that failed or hit the time limit (Slurm sends SIGTERM first: caustic then writes its
# checkpoint parts/part-N.ckpt) is continued by submitting that index alone, e.g.
#   sbatch --array=3 slurm-array.sh
# which finds the checkpoint and adds --resume. SHARDS stays the shard count, whatever --array says.
#
#SBATCH --job-name=caustic
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
#SBATCH --output=caustic-%A_%a.out
set -euo pipefail

SCENE=${SCENE:-scenes/pool.ron}   # the scene, relative to the submit folder
INTEGRATOR=${INTEGRATOR:-pt}      # pt, bdpt or mlt
SPP=${SPP:-256}                   # pt and bdpt: samples per pixel of the whole render
MPP=${MPP:-64}                    # mlt: mutations per pixel of the whole render
SEED=${SEED:-7}
SHARDS=${SHARDS:-4}               # the number of shards: 0-(SHARDS-1) in --array above
CAUSTIC=${CAUSTIC:-caustic}       # the binary (on every node's PATH, or a full path)

i=${SLURM_ARRAY_TASK_ID:?run me with sbatch, as an array job}
part=parts/part-$i.exr
mkdir -p parts
if [ "$INTEGRATOR" = mlt ]; then budget=(--mutations-per-pixel "$MPP"); else budget=(--spp "$SPP"); fi
resume=()
if [ -f "parts/part-$i.ckpt" ]; then resume=(--resume); fi
# One worker thread per CPU Slurm gave the task; a checkpoint every 5 minutes, so a task killed
# outright (a failed node) loses at most that much.
exec "$CAUSTIC" render "$SCENE" --integrator "$INTEGRATOR" "${budget[@]}" --seed "$SEED" \
    --shard "$i/$SHARDS" --threads "${SLURM_CPUS_PER_TASK:-1}" --snapshot-every 300 --quiet \
    ${resume[@]+"${resume[@]}"} -o "$part"
