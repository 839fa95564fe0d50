#!/usr/bin/env bash
# A Slurm job array over shards of a manifest: task I of N optimizes the contiguous slice
# [round(I*clips/N), round((I+1)*clips/N)) of the clips (MimicKit's split). Tasks are
# independent, resumable (clips whose output and summary exist are skipped; a task killed by
# scancel leaves its clip unfinished, not half-written) and each merges
# OUT_DIR/batch_summary.json from all clips' files, under a lock, when it ends. Tested on a
# one-node cluster by tests/slurm (ctest -L slurm).
#
#   sbatch --array=0-15 experiments/scripts/slurm_batch.sbatch MANIFEST.yaml CONFIG.yaml OUT_DIR
#
# motionopt reads SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT itself (--shard overrides).
# Rerun the same command to retry failed and unfinished clips; add --force via EXTRA_ARGS to
# redo all. On a small node, override the resources: sbatch --cpus-per-task=1 --mem=1G ...
#SBATCH --job-name=motionopt
#SBATCH --cpus-per-task=4
#SBATCH --mem=4G
#SBATCH --time=02:00:00
#SBATCH --output=motionopt-%A_%a.log
set -euo pipefail
manifest=${1:?usage: sbatch --array=0-N slurm_batch.sbatch MANIFEST CONFIG OUT_DIR}
config=${2:?config}
out_dir=${3:?output folder}
exe=${MOTIONOPT:-build/experiments/cli/motionopt}
cpus=${SLURM_CPUS_PER_TASK:-1}
# One clip at a time per task, all of the task's cores for it (TBB threads).
exec "$exe" batch --manifest "$manifest" --config "$config" --out-dir "$out_dir" \
  --jobs 1 --set "threads=$cpus" ${EXTRA_ARGS:-}
