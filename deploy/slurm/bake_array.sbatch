#!/usr/bin/env bash
# One task of the array per shard bake: line $SLURM_ARRAY_TASK_ID of JOBS/bake.tasks (written by
# `caustica bake-all LIBRARY --emit-jobs JOBS`), run with $CAUSTICA (default: caustica on PATH).
# A requeued task continues its shard (the emitted lines carry --resume). submit.sh sets the
# array range, the log files and the dependency of the merge job on this one.
#SBATCH --job-name=caustica-bake
#SBATCH --ntasks=1
#SBATCH --requeue
set -euo pipefail
JOBS=${1:?usage: sbatch --array=1-N bake_array.sbatch JOBS}
line=$(sed -n "${SLURM_ARRAY_TASK_ID}p" "$JOBS/bake.tasks")
[ -n "$line" ] || { echo "no task $SLURM_ARRAY_TASK_ID in $JOBS/bake.tasks" >&2; exit 2; }
eval "exec \"\${CAUSTICA:-caustica}\" $line"
