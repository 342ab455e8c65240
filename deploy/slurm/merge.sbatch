#!/usr/bin/env bash
# One task of the array per asset: line $SLURM_ARRAY_TASK_ID of JOBS/merge.tasks, the merge of
# its shards into the asset and its stamp (a whole bake's line only stamps it). Submitted by
# submit.sh with --dependency=afterok on the bake array, so it runs once every shard succeeded.
#SBATCH --job-name=caustica-merge
#SBATCH --ntasks=1
set -euo pipefail
JOBS=${1:?usage: sbatch --array=1-M merge.sbatch JOBS}
line=$(sed -n "${SLURM_ARRAY_TASK_ID}p" "$JOBS/merge.tasks")
[ -n "$line" ] || { echo "no task $SLURM_ARRAY_TASK_ID in $JOBS/merge.tasks" >&2; exit 2; }
eval "exec \"\${CAUSTICA:-caustica}\" $line"
