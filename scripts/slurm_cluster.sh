#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for running campaigns as job arrays:
#
#   scripts/slurm_cluster.sh start                 # install slurm-wlm + munge if missing, start, wait
#   scripts/slurm_cluster.sh exec sbatch ...       # any Slurm command, against this cluster
#   scripts/slurm_cluster.sh status
#   scripts/slurm_cluster.sh stop                  # cancel its jobs, stop its daemons, remove its dir
#
# Everything lives in one private directory, $ROTORFTC_SLURM_DIR (default
# ${TMPDIR:-/tmp}/rotorftc-slurm-<uid>): slurm.conf, a munge key and socket, the state and
# spool directories, logs, and the PID of each process started. The daemons are started
# directly (no systemd), as root: a private munged (own key and socket), slurmctld and slurmd,
# with no cgroups (proctrack/linuxproc, task/none). The node is "localhost" (127.0.0.1) with
# the CPUs and memory that `slurmd -C` finds, in one partition "rotorftc"; CPUs are consumable
# (select/cons_tres, CR_CPU), so two 1-CPU jobs share a 2-core node.
#
# Loopback only: slurmctld and slurmd listen on the wildcard address (0.0.0.0, whatever NodeAddr
# says; seen with Slurm 22.05), so they run in a network namespace of their own whose only
# interface is its loopback; `exec` runs a command in it with SLURM_CONF set. Jobs run there
# too (they only need the file system). Where a namespace cannot be made (no CAP_SYS_ADMIN), or with
# ROTORFTC_SLURM_NETNS=0, the daemons run in the machine's namespace on the first free ports
# from 6817 up, every configured address still 127.0.0.1. `stop` signals only the PIDs it
# recorded, after checking that each is still the process it started.
set -euo pipefail

DIR=${ROTORFTC_SLURM_DIR:-${TMPDIR:-/tmp}/rotorftc-slurm-$(id -u)}
CONF="$DIR/slurm.conf"
WAIT_S=${ROTORFTC_SLURM_WAIT_S:-60}
MARK="Written by scripts/slurm_cluster.sh"

log() { echo "slurm_cluster: $*" >&2; }
die() { log "error: $*"; exit 1; }

install_packages() {
  local missing=() p
  for p in slurm-wlm munge iproute2; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  ((${#missing[@]})) || return 0
  log "installing ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
}

# First TCP port from $1 up that nothing listens on (and that is not $2).
free_port() {
  local p=$1
  while ss -Hltn "sport = :$p" | grep -q . || [ "$p" = "${2:-}" ]; do
    p=$((p + 1))
    ((p < $1 + 200)) || die "no free TCP port in $1..$p"
  done
  echo "$p"
}

# PID recorded in $DIR/pids/$1, if that process is still the one we started: its command line
# names our directory, so a PID reused by another process is never touched.
live_pid() {
  local f="$DIR/pids/$1" pid
  [ -s "$f" ] || return 1
  pid=$(<"$f")
  [ -r "/proc/$pid/cmdline" ] || return 1
  tr '\0' ' ' <"/proc/$pid/cmdline" | grep -qF -- "$DIR" || return 1
  echo "$pid"
}

# The PID a daemon wrote to its PID file (waits for the file for up to 10 s).
pid_from_file() {
  local f=$1 i
  for ((i = 0; i < 100; i++)); do
    [ -s "$f" ] && { tr -d ' \n' <"$f"; return 0; }
    sleep 0.1
  done
  return 1
}

# Runs "$@" where the daemons are: inside the cluster's network namespace, if it has one.
in_cluster() {
  local holder
  if [ "$(cat "$DIR/mode" 2>/dev/null)" = private ]; then
    holder=$(live_pid netns) || die "the cluster's network namespace is gone (stop, then start again)"
    SLURM_CONF=$CONF nsenter --net="/proc/$holder/ns/net" -- "$@"
  else
    SLURM_CONF=$CONF "$@"
  fi
}

# Starts the process that holds the cluster's network namespace open and prints its PID once
# it is inside a new namespace (creating one can block for seconds while the kernel tears down
# older ones). Tries three times; unshare's messages go to $DIR/log/netns.log.
hold_netns() {
  local try i pid
  for ((try = 0; try < 3; try++)); do
    unshare --net -- bash -c "exec -a 'rotorftc-slurm-netns $DIR' sleep infinity" \
      </dev/null >/dev/null 2>>"$DIR/log/netns.log" &
    pid=$!
    echo "$pid" >"$DIR/pids/netns"
    for ((i = 0; i < 300; i++)); do
      # Gone, or a zombie: unshare failed.
      { [ -r "/proc/$pid/stat" ] && ! grep -q '^[0-9]* (.*) Z' "/proc/$pid/stat"; } || break
      if live_pid netns >/dev/null &&
         [ "$(readlink "/proc/$pid/ns/net")" != "$(readlink /proc/self/ns/net)" ]; then
        echo "$pid"
        return 0
      fi
      sleep 0.1
    done
    kill "$pid" 2>/dev/null || true
    sleep 1
  done
  return 1
}

write_conf() {
  local ctld_port=$1 slurmd_port=$2 node
  # slurmd -C: "NodeName=<host> CPUs=2 Boards=1 SocketsPerBoard=1 ... RealMemory=24105"
  node=$(slurmd -C | head -n 1 | sed -E 's/^NodeName=[^ ]+ //')
  [[ $node == CPUs=* ]] || die "unexpected output of 'slurmd -C': $node"
  cat >"$CONF" <<EOF
# $MARK: a single-node cluster on 127.0.0.1, no cgroups.
ClusterName=rotorftc
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$DIR/munge/munge.socket
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
PlugStackConfig=$DIR/plugstack.conf
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
InactiveLimit=0
KillWait=5
MinJobAge=600
NodeName=localhost NodeAddr=127.0.0.1 NodeHostname=localhost $node State=UNKNOWN
PartitionName=rotorftc Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
  : >"$DIR/plugstack.conf"
}

node_state() { in_cluster sinfo -h -n localhost -o %T 2>/dev/null | head -n 1; }

start() {
  if [ -f "$CONF" ] && { live_pid slurmctld || live_pid slurmd || live_pid munged || live_pid netns; } >/dev/null; then
    die "a cluster is already running in $DIR (scripts/slurm_cluster.sh stop first)"
  fi
  install_packages
  # Reuse the directory only if it is empty or a stopped cluster's (never delete anything else).
  if [ -d "$DIR" ] && [ -n "$(ls -A "$DIR")" ]; then
    grep -qs "$MARK" "$CONF" || die "$DIR exists and is not a cluster directory"
    rm -rf "$DIR"
  fi
  mkdir -p "$DIR"
  chmod 700 "$DIR"
  mkdir -p "$DIR"/{munge,state,spool,run,log,pids}
  echo "# $MARK (being started)" >"$CONF"

  # munge: a private key and socket, so the cluster needs nothing from /etc/munge or /run.
  # The socket's directory is world-searchable (munged asks for it), its key file root-only.
  chmod 711 "$DIR" "$DIR/munge"
  dd if=/dev/urandom of="$DIR/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$DIR/munge/munge.key"
  munged --force --key-file="$DIR/munge/munge.key" --socket="$DIR/munge/munge.socket" \
    --pid-file="$DIR/run/munged.pid" --log-file="$DIR/log/munged.log" \
    --seed-file="$DIR/munge/munged.seed" \
    || die "munged did not start; see $DIR/log/munged.log"
  pid_from_file "$DIR/run/munged.pid" >"$DIR/pids/munged" || die "munged wrote no PID file"
  munge -n -S "$DIR/munge/munge.socket" | unmunge -S "$DIR/munge/munge.socket" >/dev/null \
    || die "munge does not answer on $DIR/munge/munge.socket; see $DIR/log/munged.log"

  # The network namespace: held open by a sleeping process whose name carries our directory.
  local ctld_port slurmd_port mode=machine holder
  if [ "${ROTORFTC_SLURM_NETNS:-1}" != 0 ] && unshare --net -- true 2>/dev/null; then
    holder=$(hold_netns) || die "could not make a network namespace; see $DIR/log/netns.log"
    # lo up, plus a second loopback address: glibc's getaddrinfo(AI_ADDRCONFIG), which Slurm uses
    # to bind, finds no IPv4 when 127.0.0.1 is the only address.
    nsenter --net="/proc/$holder/ns/net" -- ip link set lo up || die "could not bring up lo in the namespace"
    nsenter --net="/proc/$holder/ns/net" -- ip addr add 127.0.0.2/8 dev lo || die "could not add 127.0.0.2 to lo"
    mode=private
    ctld_port=${ROTORFTC_SLURMCTLD_PORT:-6817}
    slurmd_port=$((ctld_port + 1))
  else
    log "no private network namespace here; the daemons use the machine's (loopback addresses only)"
    ctld_port=$(free_port "${ROTORFTC_SLURMCTLD_PORT:-6817}")
    slurmd_port=$(free_port $((ctld_port + 1)) "$ctld_port")
  fi
  echo "$mode" >"$DIR/mode"
  write_conf "$ctld_port" "$slurmd_port"

  in_cluster slurmctld -f "$CONF" || die "slurmctld did not start; see $DIR/log/slurmctld.log"
  pid_from_file "$DIR/run/slurmctld.pid" >"$DIR/pids/slurmctld" || die "slurmctld wrote no PID file; see $DIR/log/slurmctld.log"
  in_cluster slurmd -f "$CONF" -N localhost || die "slurmd did not start; see $DIR/log/slurmd.log"
  pid_from_file "$DIR/run/slurmd.pid" >"$DIR/pids/slurmd" || die "slurmd wrote no PID file; see $DIR/log/slurmd.log"

  local i state=""
  for ((i = 0; i < WAIT_S * 4; i++)); do
    state=$(node_state || true)
    [ "$state" = idle ] && break
    live_pid slurmctld >/dev/null || die "slurmctld exited; see $DIR/log/slurmctld.log"
    live_pid slurmd >/dev/null || die "slurmd exited; see $DIR/log/slurmd.log"
    sleep 0.25
  done
  [ "$state" = idle ] || die "node not idle after ${WAIT_S}s (state '${state}'); logs in $DIR/log"
  log "up: node localhost idle; slurmctld on 127.0.0.1:$ctld_port, slurmd on 127.0.0.1:$slurmd_port (network namespace: $mode)"
  log "Slurm commands: $0 exec sbatch|squeue|sinfo|scancel ..."
}

stop() {
  [ -d "$DIR" ] || { log "nothing to stop ($DIR does not exist)"; return 0; }
  [ -z "$(ls -A "$DIR")" ] || grep -qs "$MARK" "$CONF" || die "$DIR is not a cluster directory; left alone"
  local pid name i
  # Cancel this cluster's jobs first, so that no job outlives the daemons.
  if live_pid slurmctld >/dev/null; then
    in_cluster scancel --full --quiet --partition=rotorftc 2>/dev/null || true
    for ((i = 0; i < 60; i++)); do
      [ -z "$(in_cluster squeue -h -t running,completing -o %i 2>/dev/null)" ] && break
      sleep 0.25
    done
  fi
  for name in slurmd slurmctld munged netns; do
    pid=$(live_pid "$name") || continue
    kill -TERM "$pid" 2>/dev/null || true
    # Gone, or a zombie (empty command line) waiting for its parent to reap it.
    for ((i = 0; i < 100; i++)); do
      live_pid "$name" >/dev/null || break
      sleep 0.1
    done
    if live_pid "$name" >/dev/null; then
      log "$name ($pid) did not stop on SIGTERM; sending SIGKILL"
      kill -KILL "$pid" 2>/dev/null || true
    fi
  done
  rm -rf "$DIR"
  log "stopped; removed $DIR"
}

status() {
  local name pid rc=0
  [ -f "$CONF" ] || { echo "no cluster in $DIR"; return 3; }
  echo "directory: $DIR (network namespace: $(cat "$DIR/mode" 2>/dev/null || echo unknown))"
  for name in munged slurmctld slurmd; do
    if pid=$(live_pid "$name"); then echo "$name: running (pid $pid)"; else echo "$name: not running"; rc=3; fi
  done
  if ((rc == 0)); then
    in_cluster sinfo -N -o "%N %T %c %m" || rc=3
    in_cluster squeue || rc=3
  fi
  return "$rc"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  exec)
    shift
    (($#)) || die "usage: $0 exec COMMAND [ARGS...]"
    grep -qs "$MARK" "$CONF" || die "no cluster in $DIR"
    in_cluster "$@"
    ;;
  *) echo "usage: $0 start|stop|status|exec COMMAND...   (directory: \$ROTORFTC_SLURM_DIR = $DIR)" >&2; exit 2 ;;
esac
