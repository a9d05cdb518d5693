#!/usr/bin/env bash
# A Monte-Carlo set (or sweep) over a Slurm cluster: a job array of N tasks, task I runs
# `formsim run --shard I/N` into its own folder of a shared file system; a dependent job merges
# them into the table one run on one machine gives (same per-seed hashes).
#
#   sbatch cluster/slurm-array.sh            # from the folder that holds scenarios/ and out/
#
# Keep --array=0-(N-1) and SHARDS=N equal; each task uses --cpus-per-task threads.
#SBATCH --job-name=formsim-mc
#SBATCH --array=0-3
#SBATCH --cpus-per-task=2
#SBATCH --mem=512M
#SBATCH --time=01:00:00
#SBATCH --output=out/slurm/%A_%a.log
set -euo pipefail

SHARDS=4
SCENARIO=${SCENARIO:-scenarios/mekf-fast-variable-q.toml}
OUT=${OUT:-out/mc-$SLURM_ARRAY_JOB_ID}

formsim run "$SCENARIO" --inprocess --no-plots --monte-carlo 64 \
  --sweep vehicle.1.estimator.process_noise=variable,constant \
  --shard "$SLURM_ARRAY_TASK_ID/$SHARDS" --jobs "$SLURM_CPUS_PER_TASK" \
  --out "$OUT/shard-$SLURM_ARRAY_TASK_ID"

# The last task to finish is not known in advance: task 0 queues the merge after the whole array.
if [ "$SLURM_ARRAY_TASK_ID" = 0 ]; then
  dirs=$(for i in $(seq 0 $((SHARDS - 1))); do printf '%s ' "$OUT/shard-$i"; done)
  sbatch --dependency=afterok:"$SLURM_ARRAY_JOB_ID" --job-name=formsim-merge --output="$OUT/merge.log" \
    --wrap="formsim merge $dirs --out $OUT/all"
fi
