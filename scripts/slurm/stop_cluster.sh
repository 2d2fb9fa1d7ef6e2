#!/usr/bin/env bash
# Stop the single-node SLURM cluster of scripts/slurm/start_cluster.sh: cancel the jobs left
# in it, then stop slurmd, slurmctld and munged, each only if this script's state directory
# has a PID file naming a live process of that name (a daemon started otherwise is left
# alone). Running it twice, or with nothing running, is harmless.
#
#   sudo scripts/slurm/stop_cluster.sh
#
# Settings (environment): SPHSHOCK_SLURM_STATE, the state directory  [/var/lib/sphshock-slurm]
set -euo pipefail

STATE=${SPHSHOCK_SLURM_STATE:-/var/lib/sphshock-slurm}

say() { echo "stop_cluster: $*"; }
die() { echo "stop_cluster: error: $*" >&2; exit 1; }

[ "$(id -u)" = 0 ] || die "this script must run as root (the daemons run as root and munge); run: sudo $0"

# live_pid FILE NAME, is_running PID NAME
# shellcheck source=scripts/slurm/common.sh
. "$(dirname "${BASH_SOURCE[0]}")/common.sh"

# Jobs still queued or running would leave job steps behind when slurmd stops.
if [ -n "$(live_pid "$STATE/slurmctld.pid" slurmctld)" ] && command -v squeue > /dev/null; then
    jobs=$(squeue -h -t PENDING,RUNNING,CONFIGURING,COMPLETING,SUSPENDED -o '%i' 2>/dev/null || true)
    if [ -n "$jobs" ]; then
        say "cancelling jobs $(echo "$jobs" | tr '\n' ' ')"
        # shellcheck disable=SC2086
        scancel $jobs 2>/dev/null || true
        for _ in $(seq 40); do
            [ -z "$(squeue -h -t RUNNING,COMPLETING -o '%i' 2>/dev/null || true)" ] && break
            sleep 0.5
        done
    fi
fi

status=0
for name in slurmd slurmctld munged; do
    file="$STATE/$name.pid"
    pid=$(live_pid "$file" "$name")
    if [ -z "$pid" ]; then
        [ -e "$file" ] && rm -f "$file"
        say "$name: not running from $STATE (nothing to stop)"
        continue
    fi
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 100); do
        is_running "$pid" "$name" || break
        sleep 0.1
    done
    if is_running "$pid" "$name"; then
        say "$name (pid $pid) ignored SIGTERM for 10 s: sending SIGKILL"
        kill -KILL "$pid" 2>/dev/null || true
        sleep 0.5
    fi
    if is_running "$pid" "$name"; then
        echo "stop_cluster: error: $name (pid $pid) is still running" >&2
        status=1
    else
        rm -f "$file"
        say "$name (pid $pid) stopped"
    fi
done
exit $status
