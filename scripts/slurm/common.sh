# Shared by start_cluster.sh and stop_cluster.sh (sourced, not run).

# The live PID in a PID file whose process has the given name (nothing otherwise).
live_pid() {
    local file=$1 name=$2 pid
    [ -s "$file" ] || return 0
    pid=$(tr -dc '0-9' < "$file")
    [ -n "$pid" ] && [ -r "/proc/$pid/comm" ] || return 0
    is_running "$pid" "$name" && echo "$pid"
    return 0
}

# Whether process $1 exists, is named $2 and is not a zombie.
is_running() {
    local stat
    stat=$(cat "/proc/$1/stat" 2>/dev/null) || return 1
    [ "$(cat "/proc/$1/comm" 2>/dev/null)" = "$2" ] && [ "$(echo "${stat##*) }" | cut -c1)" != Z ]
}
