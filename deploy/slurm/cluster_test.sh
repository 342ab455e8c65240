#!/usr/bin/env bash
# The Slurm deployment tested for real (`./run.sh cluster-test`; ctest runs it when Slurm and
# munge are installed): a single-node cluster started on this machine from Debian's packages
# (munged, slurmctld, slurmd), configured on localhost only, in a temporary folder, stopped
# afterwards; submit.sh bakes a sample scene in 4 shards through it (array job, then the merge
# job after it) and the asset must equal a local bake to the byte.
#   deploy/slurm/cluster_test.sh CAUSTICA_BINARY
# Exit 0: passed; 77: skipped (Slurm or munge missing, or not root); anything else: failed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
export CAUSTICA=${1:?usage: cluster_test.sh CAUSTICA_BINARY}
for tool in munged mungekey slurmctld slurmd sbatch squeue scontrol sinfo; do
  command -v "$tool" >/dev/null || { echo "cluster-test: SKIPPED: no $tool (Debian: slurmctld slurmd slurm-client munge)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "cluster-test: SKIPPED: the daemons run as root here"; exit 77; }

T=$(mktemp -d /tmp/caustica-slurm.XXXXXX)
node=$(hostname -s)
log() { printf '[cluster-test] %s\n' "$*"; }
stop() {
  SLURM_CONF=$T/slurm.conf scontrol shutdown >/dev/null 2>&1 || true
  for p in slurmd slurmctld munged; do [ -f "$T/$p.pid" ] && kill "$(cat "$T/$p.pid")" 2>/dev/null || true; done
  sleep 1
  for p in slurmd slurmctld munged; do [ -f "$T/$p.pid" ] && kill -9 "$(cat "$T/$p.pid")" 2>/dev/null || true; done
  if [ "${keep:-0}" = 1 ]; then log "kept $T"; else rm -rf "$T"; fi
}
trap stop EXIT
fail() { log "FAILED: $*"; for f in "$T"/*.log "$T"/jobs/*.log; do [ -f "$f" ] && { echo "--- $f"; tail -20 "$f"; }; done; keep=1; exit 1; }

# 1. munge, on its own socket and key.
mkdir -p "$T/munge" "$T/state" "$T/spool"
chmod 700 "$T/munge"
mungekey --create --keyfile="$T/munge/munge.key" >/dev/null 2>&1 || dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge/munge.key"
munged --force --socket="$T/munge/munge.socket" --key-file="$T/munge/munge.key" --pid-file="$T/munged.pid" \
       --log-file="$T/munged.log" --seed-file="$T/munge/munged.seed" || fail "munged did not start"

# 2. Slurm on localhost, ports free here, no cgroups (processes tracked by their parent ids).
port() { local p; while :; do p=$((20000 + RANDOM % 20000)); ! (exec 3<>/dev/tcp/127.0.0.1/$p) 2>/dev/null && { echo $p; return; }; done; }
ctld_port=$(port) d_port=$(port)
cat > "$T/slurm.conf" <<CONF
ClusterName=caustica-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/munge/munge.socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=caustica Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$T/slurm.conf
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for i in $(seq 60); do
  state=$(sinfo -h -n "$node" -o %t 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 1
done
[ "$state" = idle ] || fail "the node is not idle after 60 s (state '$state')"
log "single-node Slurm up: $node, ports $ctld_port/$d_port, in $T"

# 3. A sample scene in 4 shards through submit.sh, and the same bake here.
mkdir -p "$T/lib"
cp "$root/tests/data/tiny_sphere.json" "$T/lib/ball.json"
"$CAUSTICA" bake "$T/lib/ball.json" -o "$T/local.caustic" --quiet >/dev/null
start=$(date +%s)
"$here/submit.sh" "$T/lib/ball.json" --shards 4 --jobs "$T/jobs" --wait -- --time=10 || fail "the jobs did not succeed"
log "4 shard tasks and the merge ran in $(( $(date +%s) - start )) s"
[ -f "$T/lib/ball.caustic" ] || fail "no merged asset"
cmp "$T/lib/ball.caustic" "$T/local.caustic" || fail "the cluster's asset differs from the local bake"
[ "$(ls "$T"/jobs/bake-*.log | wc -l)" = 4 ] || fail "not 4 array tasks"
"$CAUSTICA" bake-all "$T/lib/ball.json" | grep -q "up to date" || fail "the merge did not stamp the asset"
log "PASSED: the cluster's asset equals the local bake byte for byte; bake-all finds it up to date"
