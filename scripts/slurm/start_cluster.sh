#!/usr/bin/env bash
# Start a single-node SLURM cluster on this machine, for trying and testing the workflow's
# SLURM profile (profiles/slurm) without a real cluster:
#
#   sudo scripts/slurm/start_cluster.sh      # install if missing, start, wait for the node
#   sinfo; squeue --states=all               # the cluster is now usable by anyone here
#   sudo scripts/slurm/stop_cluster.sh       # stop what this script started
#
# Needs root, Debian 12 (its slurmctld, slurmd, slurm-client and munge packages, Slurm 22.05;
# installed with apt-get when missing) and no systemd: the daemons run without cgroups
# (proctrack/linuxproc, task/none) and without accounting (no slurmdbd), so `sacct` does not
# work: query jobs with `squeue --states=all` (finished jobs stay listed for MinJobAge).
#
# What it does, each step only when not done yet (running it twice is harmless):
#   - installs the four packages (without starting their init scripts);
#   - creates /etc/munge/munge.key if there is none, starts munged as the munge user (its
#     default log /var/log/munge/munged.log) unless a munged already answers;
#   - writes /etc/slurm/slurm.conf (refusing to replace one it did not write) with the node
#     line of `slurmd -C` and one partition holding the node;
#   - starts slurmctld and slurmd, their PID files, logs and spool in the state directory;
#   - waits until `sinfo` shows the node idle.
#
# Settings (environment):
#   SPHSHOCK_SLURM_STATE      state directory (PID files, logs, spool)  [/var/lib/sphshock-slurm]
#   SPHSHOCK_SLURM_PARTITION  name of the partition (the default one)   [normal]
#   SPHSHOCK_SLURM_MEM_PER_CPU  DefMemPerCPU in MB                      [1000]
#   SPHSHOCK_SLURM_TIMEOUT    seconds to wait for the node to be idle   [60]
#
# Exit status: 0 when the node is idle; 2 when this machine cannot host the cluster (not
# root, no apt-get, not Debian 12, the install failed, a SLURM of its own is configured or
# running); 1 when a daemon fails to start or the node does not become idle. Each failure
# prints one line saying why (and the end of the daemon's log).
set -euo pipefail

STATE=${SPHSHOCK_SLURM_STATE:-/var/lib/sphshock-slurm}
PARTITION=${SPHSHOCK_SLURM_PARTITION:-normal}
MEM_PER_CPU=${SPHSHOCK_SLURM_MEM_PER_CPU:-1000}
TIMEOUT=${SPHSHOCK_SLURM_TIMEOUT:-60}
CONF=/etc/slurm/slurm.conf
MARK="# written by sphshock scripts/slurm/start_cluster.sh"
PACKAGES=(slurmctld slurmd slurm-client munge)
MUNGE_SOCKET=/run/munge/munge.socket.2
MUNGE_PIDFILE=/run/munge/munged.pid

say() { echo "start_cluster: $*"; }
die() { echo "start_cluster: error: $*" >&2; exit 1; }
cannot() { echo "start_cluster: cannot host a SLURM cluster here: $*" >&2; exit 2; }

# live_pid FILE NAME, is_running PID NAME
# shellcheck source=scripts/slurm/common.sh
. "$(dirname "${BASH_SOURCE[0]}")/common.sh"

# A process of this name that is not the one in our PID file (another installation's).
foreign_pid() {
    local name=$1 ours=$2 pid
    for pid in $(pgrep -x "$name" || true); do
        [ "$pid" != "$ours" ] && is_running "$pid" "$name" && { echo "$pid"; return 0; }
    done
    return 0
}

show_log() {
    local file=$1
    [ -r "$file" ] && { echo "--- last lines of $file:" >&2; tail -n 15 "$file" >&2; }
    return 0
}

# --- can this machine host it? ------------------------------------------------------------
[ "$(id -u)" = 0 ] || cannot "this script must run as root (it installs packages and starts daemons as root and as the munge user); run: sudo $0"
if ! command -v dpkg-query > /dev/null || ! command -v apt-get > /dev/null; then
    cannot "no apt-get/dpkg-query: this script uses Debian 12's packages"
fi

missing=()
for pkg in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" \
        || missing+=("$pkg")
done
if [ ${#missing[@]} -gt 0 ]; then
    # shellcheck disable=SC1091
    . /etc/os-release 2>/dev/null || true
    [ "${ID:-}" = debian ] && [ "${VERSION_ID:-}" = 12 ] \
        || cannot "installing ${missing[*]} needs Debian 12 (bookworm); this is ${PRETTY_NAME:-an unknown system}"
    say "installing ${missing[*]} (apt-get)"
    # keep the packages' init scripts from starting daemons of their own
    own_policy=""
    if [ ! -e /usr/sbin/policy-rc.d ]; then
        printf '#!/bin/sh\nexit 101\n' > /usr/sbin/policy-rc.d
        chmod 755 /usr/sbin/policy-rc.d
        own_policy=yes
    fi
    install_log=$(mktemp)
    apt_install() {
        DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
            "${missing[@]}" > "$install_log" 2>&1
    }
    status=0
    apt_install || { apt-get update -q > "$install_log" 2>&1 && apt_install; } || status=$?
    [ -n "$own_policy" ] && rm -f /usr/sbin/policy-rc.d
    if [ "$status" != 0 ]; then
        tail -n 15 "$install_log" >&2
        rm -f "$install_log"
        cannot "apt-get install ${missing[*]} failed (status $status, output above)"
    fi
    rm -f "$install_log"
fi
for exe in munged slurmctld slurmd sinfo scontrol; do
    command -v "$exe" > /dev/null || cannot "$exe is not on PATH after installing ${PACKAGES[*]}"
done

mkdir -p "$STATE"
chmod 755 "$STATE"

# --- a SLURM of this machine's own? ---------------------------------------------------
ctld=$(live_pid "$STATE/slurmctld.pid" slurmctld)
slurmd_pid=$(live_pid "$STATE/slurmd.pid" slurmd)
other=$(foreign_pid slurmctld "$ctld")
[ -z "$other" ] || cannot "a slurmctld not started by this script runs (pid $other): this machine has a SLURM of its own; stop it first or use it"
other=$(foreign_pid slurmd "$slurmd_pid")
[ -z "$other" ] || cannot "a slurmd not started by this script runs (pid $other): this machine has a SLURM of its own; stop it first or use it"

if [ -e "$CONF" ] && ! head -n 1 "$CONF" | grep -qF "$MARK"; then
    cannot "$CONF exists and was not written by this script: this machine has a SLURM configuration of its own; not touching it"
fi

# --- munge ---------------------------------------------------------------------------------
if [ ! -s /etc/munge/munge.key ]; then
    say "creating /etc/munge/munge.key"
    mkdir -p /etc/munge
    mungekey --create --keyfile=/etc/munge/munge.key --force
fi
chown munge:munge /etc/munge/munge.key
chmod 400 /etc/munge/munge.key

munge_works() { munge -n 2>/dev/null | unmunge > /dev/null 2>&1; }
if munge_works; then
    pid=$(live_pid "$STATE/munged.pid" munged)
    if [ -n "$pid" ]; then
        say "munged is running (pid $pid)"
    else
        rm -f "$STATE/munged.pid"
        say "munged is running, not started by this script (stop_cluster.sh leaves it alone)"
    fi
else
    mkdir -p /run/munge /var/log/munge /var/lib/munge
    chown munge:munge /run/munge /var/log/munge /var/lib/munge
    chmod 755 /run/munge
    force=()
    # a socket left by a munged that died keeps a new one from binding
    [ -S "$MUNGE_SOCKET" ] && [ -z "$(pgrep -x munged || true)" ] && force=(--force)
    say "starting munged as user munge (log /var/log/munge/munged.log)"
    runuser -u munge -- /usr/sbin/munged "${force[@]}" \
        || { show_log /var/log/munge/munged.log; die "munged did not start (log above)"; }
    for _ in $(seq 50); do munge_works && break; sleep 0.1; done
    munge_works || { show_log /var/log/munge/munged.log; die "munged started but does not answer on $MUNGE_SOCKET"; }
    pid=$(live_pid "$MUNGE_PIDFILE" munged)
    [ -n "$pid" ] || die "munged runs but wrote no PID file $MUNGE_PIDFILE"
    echo "$pid" > "$STATE/munged.pid"
fi

# --- slurm.conf ------------------------------------------------------------------------------
host=$(hostname -s)
node_line=$(slurmd -C | head -n 1)
case "$node_line" in
    NodeName=*) ;;
    *) die "slurmd -C printed no node line: $node_line" ;;
esac
node_name=${node_line%% *}
node_name=${node_name#NodeName=}
mkdir -p "$STATE/slurmctld" "$STATE/slurmd"
new_conf=$(mktemp)
cat > "$new_conf" <<EOF
$MARK
# A single-node cluster for trying the workflow (state in $STATE);
# scripts/slurm/stop_cluster.sh stops it. No systemd, no cgroups, no accounting.
ClusterName=sphshock
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
SlurmctldPort=6817
SlurmdPort=6818
StateSaveLocation=$STATE/slurmctld
SlurmdSpoolDir=$STATE/slurmd
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/slurmctld.log
SlurmdLogFile=$STATE/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
DefMemPerCPU=$MEM_PER_CPU
# finished jobs stay visible to squeue for 10 minutes: without accounting, squeue is how
# Snakemake (--slurm-status-command squeue) learns that a job has ended
MinJobAge=600
ReturnToService=2
SlurmdTimeout=120
InactiveLimit=0
KillWait=10
$node_line NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=$PARTITION Nodes=$node_name Default=YES MaxTime=INFINITE State=UP
EOF
if [ -n "$ctld" ] || [ -n "$slurmd_pid" ]; then
    cmp -s "$new_conf" "$CONF" \
        || say "note: $CONF would change ($node_line); stop_cluster.sh and start again to apply it"
    rm -f "$new_conf"
else
    mkdir -p /etc/slurm
    mv "$new_conf" "$CONF"
    chmod 644 "$CONF"
fi

# --- the daemons -----------------------------------------------------------------------------
wait_pidfile() {
    local file=$1 name=$2 log=$3
    for _ in $(seq 100); do
        [ -n "$(live_pid "$file" "$name")" ] && return 0
        sleep 0.1
    done
    show_log "$log"
    die "$name did not start (no live PID in $file; its log above)"
}

if [ -n "$ctld" ]; then
    say "slurmctld is running (pid $ctld)"
else
    say "starting slurmctld (log $STATE/slurmctld.log)"
    rm -f "$STATE/slurmctld.pid"
    # -c: a clean start, no jobs or node states from an earlier run
    slurmctld -c || { show_log "$STATE/slurmctld.log"; die "slurmctld failed to start (log above)"; }
    wait_pidfile "$STATE/slurmctld.pid" slurmctld "$STATE/slurmctld.log"
fi
if [ -n "$slurmd_pid" ]; then
    say "slurmd is running (pid $slurmd_pid)"
else
    say "starting slurmd (log $STATE/slurmd.log)"
    rm -f "$STATE/slurmd.pid"
    slurmd || { show_log "$STATE/slurmd.log"; die "slurmd failed to start (log above)"; }
    wait_pidfile "$STATE/slurmd.pid" slurmd "$STATE/slurmd.log"
fi

# --- wait for the node -------------------------------------------------------------------------
deadline=$((SECONDS + TIMEOUT))
node_state=""
while [ "$SECONDS" -lt "$deadline" ]; do
    node_state=$(sinfo -h -N -n "$node_name" -o '%T' 2>/dev/null | head -n 1 || true)
    case "$node_state" in
        idle|mixed|allocated) break ;;
        down*|drain*)
            scontrol update NodeName="$node_name" State=RESUME > /dev/null 2>&1 || true ;;
    esac
    sleep 0.5
done
case "$node_state" in
    idle|mixed|allocated) ;;
    *)
        show_log "$STATE/slurmctld.log"
        show_log "$STATE/slurmd.log"
        die "node $node_name is '${node_state:-not listed by sinfo}' after ${TIMEOUT} s, not idle (logs above; stop with scripts/slurm/stop_cluster.sh)" ;;
esac
say "node $node_name is $node_state in partition $PARTITION ($(sinfo -h -N -n "$node_name" -o '%c CPUs, %m MB'))"
