#!/usr/bin/env bash
# Bakes a library (or one scene) on a Slurm cluster: what is out of date, as an array job of
# shard bakes (one task per shard) and an array job of merges that depends on it.
#   deploy/slurm/submit.sh LIBRARY [--shards N] [--jobs DIR] [--wait] [-- SBATCH OPTIONS...]
# LIBRARY: as `caustica bake-all` takes it (LIBRARY.json, a folder of scenes, or a scene file).
# --shards N: shards per asset where the library names none (default 1). --jobs DIR: where the
# task lists and logs go (default: ./caustica-jobs-<date>), on a filesystem every node sees, as
# are the scenes and outputs. --wait: return when the merges are done, with their exit status.
# CAUSTICA: the caustica binary the nodes run (default: the one on PATH here).
# Prints the two job ids.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
[ $# -ge 1 ] || { sed -n '2,11p' "$0" >&2; exit 2; }
library=$1; shift
shards=1 jobs=caustica-jobs-$(date +%Y%m%d-%H%M%S) wait=0 sbatch_opts=()
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --wait) wait=1; shift ;;
    --) shift; sbatch_opts=("$@"); break ;;
    *) echo "submit.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
CAUSTICA=${CAUSTICA:-$(command -v caustica || true)}
[ -x "$CAUSTICA" ] || { echo "submit.sh: set CAUSTICA to the caustica binary" >&2; exit 2; }
mkdir -p "$jobs"
jobs=$(cd "$jobs" && pwd)
"$CAUSTICA" bake-all "$library" --shards "$shards" --emit-jobs "$jobs"
[ -s "$jobs/bake.tasks" ] || { echo "submit.sh: nothing to bake"; exit 0; }
n_bake=$(wc -l < "$jobs/bake.tasks") n_merge=$(wc -l < "$jobs/merge.tasks")
bake_id=$(sbatch --parsable --array=1-"$n_bake" --output="$jobs/bake-%A_%a.log" --export=ALL,CAUSTICA="$CAUSTICA" \
                 "${sbatch_opts[@]}" "$here/bake_array.sbatch" "$jobs")
merge_args=(--parsable --array=1-"$n_merge" --dependency=afterok:"${bake_id%%;*}" --kill-on-invalid-dep=yes
            --output="$jobs/merge-%A_%a.log" --export=ALL,CAUSTICA="$CAUSTICA")
[ $wait = 1 ] && merge_args+=(--wait)
echo "bake array job ${bake_id%%;*}: $n_bake shard tasks; merge array job after it: $n_merge tasks (logs in $jobs)"
merge_id=$(sbatch "${merge_args[@]}" "${sbatch_opts[@]}" "$here/merge.sbatch" "$jobs")
echo "merge job ${merge_id%%;*}"
