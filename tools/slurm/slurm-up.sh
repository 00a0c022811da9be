#!/usr/bin/env bash
# Start a single-node SLURM cluster on this machine: munge, slurmctld and slurmd
# from the Debian packages, one node with 2 CPUs in one partition `compute` (the
# partition profiles/slurm asks for). For testing the SLURM profile; needs root.
#
# Made to run inside a container: no systemd (the daemons are started directly),
# no cgroups (process tracking through /proc, no task confinement), no accounting
# database (job states from squeue, so finished jobs are kept visible for a day).
# MPI: no PMI by default (SLURM's own default); the workflow's launcher
# tools/slurm/srun-pmi2 asks for PMI-2, which the MPICH of the lammps wheel speaks.
#
# Usage: tools/slurm/slurm-up.sh     (make slurm-up); stop with tools/slurm/slurm-down.sh
set -euo pipefail

STATE=${FLOERHEO_SLURM_STATE:-/var/lib/floerheo-slurm}
CONF=/etc/slurm/slurm.conf   # srun inside a job finds its configuration only here
CPUS=2
PARTITION=compute

if [ "$(id -u)" != 0 ]; then
    echo "slurm-up: needs root (it installs packages and starts system daemons)" >&2
    exit 1
fi

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null \
   || ! command -v munged >/dev/null || ! command -v sbatch >/dev/null; then
    echo "slurm-up: installing slurmctld, slurmd, slurm-client and munge (apt)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
        slurmctld slurmd slurm-client munge >/dev/null
fi

if sinfo -h >/dev/null 2>&1 && [ -f "$STATE/slurmctld.pid" ]; then
    echo "slurm-up: already running"
    sinfo
    exit 0
fi

mkdir -p "$STATE"/{ctld,spool,log}

# munge authenticates the daemons and clients to each other.
if [ ! -s /etc/munge/munge.key ]; then
    mungekey --create --keyfile /etc/munge/munge.key
    chown munge:munge /etc/munge/munge.key
    chmod 600 /etc/munge/munge.key
fi
install -d -o munge -g munge -m 755 /run/munge
install -d -o munge -g munge -m 700 /var/lib/munge /var/log/munge
if ! munge -n </dev/null >/dev/null 2>&1; then
    runuser -u munge -- munged --pid-file=/run/munge/munged.pid
fi
for _ in $(seq 50); do munge -n </dev/null >/dev/null 2>&1 && break; sleep 0.1; done
munge -n </dev/null | unmunge >/dev/null || { echo "slurm-up: munge does not work" >&2; exit 1; }

HOST=$(hostname -s)
# Give SLURM at most the memory the node really has (slurmd drains a node that has less).
MEM_MB=$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')
MEM_MB=$(( MEM_MB > 8000 ? 8000 : MEM_MB ))

mkdir -p "$(dirname "$CONF")"
if [ -e "$CONF" ] && ! grep -q "written by floerheo tools/slurm" "$CONF"; then
    echo "slurm-up: $CONF exists and was not written by this script; not overwriting it" >&2
    exit 1
fi
cat > "$CONF" <<EOF
# written by floerheo tools/slurm/slurm-up.sh: a single-node test cluster
ClusterName=floerheo
SlurmctldHost=$HOST
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/spool
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/log/slurmctld.log
SlurmdLogFile=$STATE/log/slurmd.log
# No cgroups in a container: track job processes through /proc, no task confinement.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
# No PMI unless asked for (srun --mpi=pmi2, as tools/slurm/srun-pmi2 does): a one-rank
# LAMMPS started from a job step with PMI-2 finds the step's PMI_FD closed and aborts.
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
# Without accounting, job states come from squeue: keep finished jobs listed for a day.
MinJobAge=86400
ReturnToService=2
SlurmdParameters=config_overrides
# A job past its time limit gets SIGTERM, then SIGKILL KillWait seconds later.
KillWait=30
SchedulerType=sched/backfill
NodeName=$HOST CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=$PARTITION Nodes=$HOST Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
# The Debian packages' cgroup.conf is not read with the plugins above.

slurmctld
for _ in $(seq 100); do scontrol ping 2>/dev/null | grep -q UP && break; sleep 0.2; done
slurmd
for _ in $(seq 150); do
    state=$(sinfo -h -n "$HOST" -o %T 2>/dev/null || true)
    [ "$state" = idle ] && break
    sleep 0.2
done
if [ "$state" != idle ]; then
    echo "slurm-up: node $HOST is '$state', not idle; logs in $STATE/log" >&2
    tail -n 20 "$STATE"/log/*.log >&2
    exit 1
fi
sinfo
