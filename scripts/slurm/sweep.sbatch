#!/bin/bash
# A swarmex sweep as a Slurm job array: array task K runs shard K/SHARDS of the experiment into a folder
# of its own, OUT-shard-K (a task that is cancelled or dies resumes its shard when it is submitted
# again). When every task has ended: swarmex merge OUT-shard-* --out OUT. `swarmex slurm` writes a
# script like this one for any experiment, submits it and, with --wait, merges.
#
#   sbatch scripts/slurm/sweep.sbatch                  # experiments/paper.toml in 16 shards
#   sbatch --array=1-4 --export=ALL,SHARDS=4,EXPERIMENT=experiments/comm.toml,OUT=results/comm \
#       scripts/slurm/sweep.sbatch
#   sbatch --array=3 --export=ALL,SHARDS=4,...         # task 3 again: it resumes shard 3/4
#
# SHARDS must be the array's size (1-SHARDS); SWARMEX names the binary, SWARMEX_ARGS adds options
# (--trials 5, --set KEY=VALUE).
#SBATCH --job-name=swarmex-sweep
#SBATCH --array=1-16
#SBATCH --cpus-per-task=4
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
EXPERIMENT="${EXPERIMENT:-experiments/paper.toml}"
OUT="${OUT:-results/$(basename "$EXPERIMENT" .toml)}"
SHARDS="${SHARDS:-16}"
# shellcheck disable=SC2086 # SWARMEX_ARGS is a list of options
"${SWARMEX:-swarmex}" sweep "$EXPERIMENT" ${SWARMEX_ARGS:-} \
    --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS}" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" \
    --out "${OUT}-shard-${SLURM_ARRAY_TASK_ID}"
