#!/usr/bin/env bash
# A one-node SLURM on this machine, with accounting (slurmdbd on a local MariaDB), for the
# tests of the cluster path and for anyone who wants to try profiles/slurm-local:
#
#   tools/slurm-local.sh start DIR    install what is missing, write DIR/etc/slurm.conf and
#                                     slurmdbd.conf, start munged, mariadbd, slurmdbd,
#                                     slurmctld and slurmd, wait for the node and sacct
#   tools/slurm-local.sh stop DIR     stop them, by the pids in DIR/run/
#   tools/slurm-local.sh run DIR CMD  start, run CMD with SLURM_CONF set, stop (CMD's status)
#
# Every file (configuration, state, logs, the database) lives under DIR but for two: munged's
# socket is munge's default (/run/munge/munge.socket.2), and /etc/slurm/slurm.conf links to
# DIR's while it runs (see SYSTEM_CONF); the daemons listen on 127.0.0.1 only. Clients take
# SLURM_CONF=DIR/etc/slurm.conf. Needs root (the packages, and slurmd runs jobs as their
# user) and apt-get where a package is missing.
set -euo pipefail

PROG=slurm-local.sh
PACKAGES=(slurmctld slurmd slurmdbd slurm-client munge mariadb-server)
CLUSTER=localbalance
host=$(hostname -s)
# ports of slurmctld, slurmd, slurmdbd and MariaDB (SLURM's defaults; MariaDB's plus one,
# so that a MariaDB of the machine's own may keep 3306)
CTLD_PORT=${SLURM_LOCAL_CTLD_PORT:-6817}
SLURMD_PORT=${SLURM_LOCAL_SLURMD_PORT:-6818}
DBD_PORT=${SLURM_LOCAL_DBD_PORT:-6819}
DB_PORT=${SLURM_LOCAL_DB_PORT:-3307}
MUNGE_SOCKET=/run/munge/munge.socket.2
# where srun inside a job looks: Snakemake's job-step plugin (0.6) drops SLURM_CONF from
# the environment of the srun it runs each job's command with
SYSTEM_CONF=/etc/slurm/slurm.conf
WAIT_S=${SLURM_LOCAL_WAIT_S:-120}

refuse() { echo "$PROG: $*" >&2; exit 2; }
log() { echo "$PROG: $*" >&2; }

usage() {
    refuse "usage: $PROG start DIR | stop DIR | run DIR COMMAND...; got '${*:-nothing}'"
}

install_missing() {
    local missing=()
    for p in "${PACKAGES[@]}"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
    done
    [ ${#missing[@]} -eq 0 ] && return
    command -v apt-get >/dev/null || refuse "needs apt-get to install ${missing[*]}; install them by hand"
    log "installing ${missing[*]}"
    apt-get update -qq >&2
    # the packages' own services are not started: policy-rc.d of a container, or no systemd
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >&2
}

# wait_for SECONDS WHAT COMMAND...: until COMMAND succeeds, or refuse naming WHAT and its log
wait_for() {
    local seconds=$1 what=$2; shift 2
    for _ in $(seq "$((seconds * 2))"); do
        timeout 10 "$@" >/dev/null 2>&1 && return
        sleep 0.5
    done
    refuse "$what did not come up within ${seconds} s; see $DIR/log/"
}

write_config() {
    local cpus sockets cores threads memory
    # the node as slurmd sees it: CPUs, sockets, cores, threads, memory (MB)
    read -r cpus sockets cores threads memory < <(slurmd -C | sed -n 1p | awk '{
        for (i = 1; i <= NF; i++) { split($i, kv, "="); v[kv[1]] = kv[2] }
        print v["CPUs"], v["SocketsPerBoard"] * v["Boards"], v["CoresPerSocket"], v["ThreadsPerCore"], v["RealMemory"] }')
    # leave the submitting side (Snakemake, the local rules) 1 GB of the memory
    memory=$((memory > 2048 ? memory - 1024 : memory))
    mkdir -p "$DIR"/{etc,run,log,state,spool,munge,mysql}
    chmod 700 "$DIR/munge"
    cat > "$DIR/etc/slurm.conf" <<EOF
# One node, $host: written by tools/$PROG
ClusterName=$CLUSTER
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
PlugStackConfig=$DIR/etc/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=10
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=127.0.0.1
AccountingStoragePort=$DBD_PORT
JobCompType=jobcomp/none
# the plugin names each job's rule in its comment
AccountingStoreFlags=job_comment
# a job over its time limit is killed at once (SIGTERM, then SIGKILL 5 s later)
OverTimeLimit=0
KillWait=5
InactiveLimit=0
MinJobAge=300
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus Sockets=$sockets CoresPerSocket=$cores ThreadsPerCore=$threads RealMemory=$memory State=UNKNOWN
PartitionName=cpu Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
    cat > "$DIR/etc/slurmdbd.conf" <<EOF
# Accounting of the one-node SLURM: written by tools/$PROG
AuthType=auth/munge
DbdHost=$host
DbdAddr=127.0.0.1
DbdPort=$DBD_PORT
SlurmUser=root
PidFile=$DIR/run/slurmdbd.pid
LogFile=$DIR/log/slurmdbd.log
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort=$DB_PORT
StorageUser=slurm
StoragePass=slurm-local
StorageLoc=slurm_acct_db
EOF
    chmod 600 "$DIR/etc/slurmdbd.conf"
    # no SPANK plugins (else SLURM reads the plugstack.conf next to slurm.conf)
    : > "$DIR/etc/plugstack.conf"
}

need_root() {
    [ "$(id -u)" -eq 0 ] || refuse "needs root (to install the packages, and slurmd runs each job as its user); run it as root"
}

# stale_link: SYSTEM_CONF is a link of this tool's to a SLURM whose slurmctld is not running
# (a run killed before it could stop, its folder kept or removed)
stale_link() {
    local target old_dir pid
    [ -L "$SYSTEM_CONF" ] || return 1
    target=$(readlink "$SYSTEM_CONF")
    old_dir=${target%/etc/slurm.conf}
    [ "$old_dir" != "$target" ] || return 1
    [ -e "$target" ] || return 0
    head -n 1 "$target" | grep -q "written by tools/$PROG" || return 1
    pid=$(cat "$old_dir/run/slurmctld.pid" 2>/dev/null) || return 0
    # the pid may since be another process's
    [ "$(cat "/proc/$pid/comm" 2>/dev/null)" != slurmctld ]
}

# claim_system_conf: refuse a SLURM of the machine's own, or one of this tool's that runs;
# take over a stale link
claim_system_conf() {
    [ -e "$SYSTEM_CONF" ] || [ -L "$SYSTEM_CONF" ] || return 0
    [ "$(readlink "$SYSTEM_CONF")" != "$DIR/etc/slurm.conf" ] || return 0
    if stale_link; then
        log "$SYSTEM_CONF links to $(readlink "$SYSTEM_CONF"), a SLURM of $PROG that no longer runs; replacing the link"
        rm -f "$SYSTEM_CONF"
        return 0
    fi
    if [ -L "$SYSTEM_CONF" ] && head -n 1 "$SYSTEM_CONF" 2>/dev/null | grep -q "written by tools/$PROG"; then
        local target; target=$(readlink "$SYSTEM_CONF")
        refuse "$SYSTEM_CONF links to $target, a SLURM of $PROG that runs; stop it first ($PROG stop ${target%/etc/slurm.conf})"
    fi
    refuse "$SYSTEM_CONF exists: this machine has a SLURM of its own; use it, or move the file away"
}

start() {
    need_root
    [ -z "$(ls -A "$DIR")" ] || refuse "$DIR holds files (a SLURM of $PROG, running or stopped?); allowed: an empty or new folder"
    install_missing
    claim_system_conf
    trap stop_all EXIT   # from here on, a start that fails stops what it started
    write_config
    mkdir -p "$(dirname "$SYSTEM_CONF")"
    ln -sfn "$DIR/etc/slurm.conf" "$SYSTEM_CONF"
    export SLURM_CONF=$DIR/etc/slurm.conf

    # munge, with a key of its own, on munge's default socket: SLURM's clients (sacctmgr's
    # connection to slurmdbd) do not all follow AuthInfo=socket=
    [ ! -S "$MUNGE_SOCKET" ] || ! munge -n -S "$MUNGE_SOCKET" >/dev/null 2>&1 \
        || refuse "a munged already answers on $MUNGE_SOCKET; stop it first (its key is not this SLURM's)"
    mkdir -p "$(dirname "$MUNGE_SOCKET")"
    dd if=/dev/urandom of="$DIR/munge/munge.key" bs=1024 count=1 status=none
    chmod 400 "$DIR/munge/munge.key"
    munged --force --key-file="$DIR/munge/munge.key" --socket="$MUNGE_SOCKET" \
        --pid-file="$DIR/run/munged.pid" --log-file="$DIR/log/munged.log" --seed-file="$DIR/munge/seed"
    wait_for 20 munged munge -n -S "$MUNGE_SOCKET"

    # MariaDB, on its own data folder, socket and port
    mariadb-install-db --user=root --datadir="$DIR/mysql" --auth-root-authentication-method=socket \
        > "$DIR/log/mariadb-install.log" 2>&1
    mariadbd --no-defaults --user=root --datadir="$DIR/mysql" --socket="$DIR/run/mysql.sock" \
        --port="$DB_PORT" --bind-address=127.0.0.1 --pid-file="$DIR/run/mariadbd.pid" \
        --log-error="$DIR/log/mariadbd.log" --innodb-buffer-pool-size=256M --innodb-lock-wait-timeout=900 &
    echo $! > "$DIR/run/mariadbd.pid"
    wait_for 60 mariadbd mariadb --no-defaults --socket="$DIR/run/mysql.sock" -e "select 1"
    mariadb --no-defaults --socket="$DIR/run/mysql.sock" <<EOF
CREATE USER 'slurm'@'127.0.0.1' IDENTIFIED BY 'slurm-local';
CREATE USER 'slurm'@'localhost' IDENTIFIED BY 'slurm-local';
GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1';
GRANT ALL ON slurm_acct_db.* TO 'slurm'@'localhost';
EOF

    # slurmdbd finds slurmdbd.conf next to SLURM_CONF's slurm.conf
    slurmdbd
    wait_for 60 slurmdbd sacctmgr -n list cluster
    sacctmgr -i add cluster "$CLUSTER" >/dev/null
    slurmctld
    slurmd
    wait_for "$WAIT_S" "the node" sh -c 'sinfo -h -N -o "%T" | grep -qx idle'
    wait_for 60 sacct sacct -n -X
    log "SLURM runs: SLURM_CONF=$SLURM_CONF ($(sinfo -h -N -o '%N %c CPUs %m MB %T'))"
}

# stop_pid NAME: TERM the daemon of DIR/run/NAME.pid, wait for it, KILL it after 30 s
stop_pid() {
    local file=$DIR/run/$1.pid pid
    [ -s "$file" ] || return 0
    pid=$(cat "$file")
    if kill -0 "$pid" 2>/dev/null; then
        kill -TERM "$pid"
        for _ in $(seq 60); do kill -0 "$pid" 2>/dev/null || break; sleep 0.5; done
        kill -0 "$pid" 2>/dev/null && { log "$1 ($pid) ignored TERM; killing it"; kill -KILL "$pid"; }
    fi
    rm -f "$file"
}

stop_all() {
    for daemon in slurmd slurmctld slurmdbd mariadbd munged; do
        stop_pid "$daemon"
    done
    [ "$(readlink "$SYSTEM_CONF" 2>/dev/null)" != "$DIR/etc/slurm.conf" ] || rm -f "$SYSTEM_CONF"
    log "SLURM of $DIR stopped"
}

stop() {
    [ -d "$DIR/run" ] || refuse "$DIR has no SLURM of $PROG (no $DIR/run)"
    stop_all
}

[ $# -ge 2 ] || usage "$@"
COMMAND=$1
DIR=$(mkdir -p "$2" && cd "$2" && pwd)
shift 2
case $COMMAND in
    start)
        [ $# -eq 0 ] || usage
        start
        trap - EXIT
        ;;
    stop) [ $# -eq 0 ] || usage; stop ;;
    run)
        [ $# -gt 0 ] || usage
        start   # leaves the trap that stops the SLURM when the command ends
        status=0
        SLURM_CONF=$DIR/etc/slurm.conf "$@" || status=$?
        exit $status
        ;;
    *) usage "$COMMAND" ;;
esac
