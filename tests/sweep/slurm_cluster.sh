#!/bin/sh
# A private single-node Slurm cluster for tests (shared/notes/slurm-single-node.md): munge,
# slurmctld and slurmd on this host, a SLURM_CONF of its own in DIR, ports of its own.
#   tests/sweep/slurm_cluster.sh start DIR   -> prints "export SLURM_CONF=DIR/slurm.conf" on success
#   tests/sweep/slurm_cluster.sh stop DIR    -> stops the daemons it started (and munged if it did)
# start exits non-zero with one line on stderr saying why when the cluster cannot be had.
set -u
cmd=$1
dir=$2

fail() { echo "slurm_cluster: $*" >&2; exit 1; }

stop() {
  for f in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munged.pid.ours"; do
    [ -f "$f" ] || continue
    pid=$(cat "$f" 2>/dev/null)
    [ -n "$pid" ] && kill "$pid" 2>/dev/null
    i=0
    while [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null && [ $i -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
    [ -n "$pid" ] && kill -9 "$pid" 2>/dev/null
    rm -f "$f"
  done
}

if [ "$cmd" = stop ]; then stop; exit 0; fi
[ "$cmd" = start ] || fail "usage: slurm_cluster.sh start|stop DIR"

for p in slurmctld slurmd sbatch squeue sinfo munged munge unmunge; do
  command -v "$p" >/dev/null 2>&1 || [ -x "/usr/sbin/$p" ] || fail "$p is not installed (Debian: slurm-wlm, munge; make deps)"
done
[ "$(id -u)" = 0 ] || fail "needs root (slurmd runs jobs as their users)"
mkdir -p "$dir" || fail "cannot create $dir"

# munge: reuse a running daemon, else start ours as its user
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  [ -f /etc/munge/munge.key ] || { mungekey -c >/dev/null 2>&1 && chown munge:munge /etc/munge/munge.key; } ||
    fail "no /etc/munge/munge.key and mungekey could not make one"
  mkdir -p /run/munge && chown munge:munge /run/munge
  su -s /bin/sh munge -c /usr/sbin/munged 2>"$dir/munged.err" || fail "munged did not start: $(head -c 200 "$dir/munged.err")"
  i=0
  until munge -n 2>/dev/null | unmunge >/dev/null 2>&1; do
    i=$((i + 1)); [ $i -gt 50 ] && fail "munge does not answer"; sleep 0.1
  done
  for f in /run/munge/munged.pid /var/run/munge/munged.pid; do [ -f "$f" ] && cp "$f" "$dir/munged.pid.ours" && break; done
fi

host=$(hostname -s)
cpus=$(nproc)
# ports of its own: 17000-18998 by our process id, skipping ones in use
base=$((17000 + ($$ % 1000) * 2))
while ss -ltn 2>/dev/null | grep -qE ":($base|$((base + 1)))\b"; do base=$((base + 2)); done
mkdir -p "$dir/spool" "$dir/state"
cat >"$dir/slurm.conf" <<CONF
ClusterName=hevlabtest
SlurmctldHost=$host
SlurmctldPort=$base
SlurmdPort=$((base + 1))
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmdSpoolDir=$dir/spool
StateSaveLocation=$dir/state
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmUser=root
ReturnToService=2
MpiDefault=none
NodeName=$host CPUs=$cpus RealMemory=2000 State=UNKNOWN
PartitionName=p Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"
slurmctld >"$dir/ctld.out" 2>&1 || { stop; fail "slurmctld did not start: $(tail -c 300 "$dir/slurmctld.log" 2>/dev/null)"; }
slurmd >"$dir/d.out" 2>&1 || { stop; fail "slurmd did not start: $(tail -c 300 "$dir/slurmd.log" 2>/dev/null)"; }
i=0
until [ "$(sinfo -h -o %T 2>/dev/null)" = idle ]; do
  i=$((i + 1))
  [ $i -gt 100 ] && { state=$(sinfo -h -o %T 2>&1); stop; fail "the node is not idle after 10 s ($state)"; }
  sleep 0.1
done
echo "export SLURM_CONF=$dir/slurm.conf"
