#!/usr/bin/env bash
# Stop the single-node SLURM cluster of tools/slurm/slurm-up.sh: slurmd, slurmctld and
# munged, each by the process id it wrote. Jobs still running are cancelled first.
set -euo pipefail

STATE=${FLOERHEO_SLURM_STATE:-/var/lib/floerheo-slurm}

stop() {  # stop the process whose id is in file $1 and wait for it to end
    local pidfile=$1 pid
    [ -s "$pidfile" ] || return 0
    pid=$(cat "$pidfile")
    if kill -0 "$pid" 2>/dev/null; then
        kill "$pid"
        for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        kill -0 "$pid" 2>/dev/null && kill -9 "$pid"
    fi
    rm -f "$pidfile"
}

if [ -s "$STATE/slurmctld.pid" ]; then
    scancel --full --quiet --user=root 2>/dev/null || true
fi
stop "$STATE/slurmd.pid"
stop "$STATE/slurmctld.pid"
stop /run/munge/munged.pid
echo "slurm-down: stopped"
