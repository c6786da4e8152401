#!/bin/bash
# A sweep as a Slurm job array: task i of n runs shard i/n with the CPUs Slurm gives it and
# writes out/shard-i.jsonl; merge afterwards (docs/sweeps.md):
#   sbatch --array=1-32 docs/examples/sweep-slurm.sh
#   sbatch --dependency=afterok:<job> --wrap "npm run --silent sim -- sweep merge $(cat sweep.params) out/shard-*.jsonl > out/sweep.jsonl"
#SBATCH --job-name=ebike-sweep
#SBATCH --cpus-per-task=4
#SBATCH --mem-per-cpu=512M
#SBATCH --time=00:30:00
#SBATCH --output=out/slurm-%A_%a.log
set -euo pipefail
mkdir -p out
# The sweep's parameters, one file so the merge uses exactly the same ones.
if [ ! -f sweep.params ]; then
  echo "--route reconstructed-test-drive-1 --param rider-mass-kg=50:120:1 --param gear=1.2:4.6:0.05 --param strategy=off,always,stops,descent --param preset=prototype,geared-250w-36v,dd-500w-48v-regen,hub-750w-52v" > sweep.params
fi
N=${SLURM_ARRAY_TASK_COUNT:?run with sbatch --array=1-N}
I=${SLURM_ARRAY_TASK_ID}
# shellcheck disable=SC2046
npm run --silent sim -- sweep $(cat sweep.params) --shard "$I/$N" --workers "${SLURM_CPUS_PER_TASK:-1}" --jsonl > "out/shard-$I.jsonl"
