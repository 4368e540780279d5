#!/bin/bash
# The merge step as a job of its own, run once every task of the array job has succeeded:
#   job=$(sbatch --parsable slurm-array.sh)
#   sbatch --dependency=afterok:$job slurm-merge.sh
# It refuses a set with a shard missing, given twice or from another render, naming the file.
#
#SBATCH --job-name=caustic-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=caustic-merge-%j.out
set -euo pipefail
exec "${CAUSTIC:-caustic}" merge parts/ -o image.exr
