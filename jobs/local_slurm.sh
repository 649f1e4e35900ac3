#!/usr/bin/env bash
# A real single-node Slurm on this machine, for the job tests (and for trying the scripts).
#
#   sudo bash jobs/local_slurm.sh up [MPI_DEFAULT]   install, configure, start, wait until idle
#   sudo bash jobs/local_slurm.sh mpi-default VALUE  set MpiDefault (none, pmix, pmi2) and reconfigure
#   sudo bash jobs/local_slurm.sh down               stop the daemons (packages and config stay)
#   bash jobs/local_slurm.sh status                  sinfo, or exit 1 when no controller answers
#
# For a fresh Debian machine, as root (CI: .ci/run). It installs Debian's slurm-wlm and munge,
# makes a munge key if there is none, writes /etc/slurm/slurm.conf for this one node sized by
# `slurmd -C` (its CPUs, sockets, cores, threads and memory), starts munged, slurmctld and slurmd
# without systemd (containers have none) and waits until the node is idle. MpiDefault starts as
# Debian's default, none, unless given. Everything it writes lies under /etc/slurm,
# /var/spool/slurm, /var/log/slurm and /run/slurm. Not for a machine that already runs a Slurm:
# `up` refuses when a slurm.conf it did not write is there.
set -euo pipefail

conf=/etc/slurm/slurm.conf
mark="# written by sph-mpi jobs/local_slurm.sh"
spool=/var/spool/slurm
logs=/var/log/slurm
run=/run/slurm

die() { echo "local_slurm: $*" >&2; exit 1; }
need_root() { [ "$(id -u)" = 0 ] || die "$1 needs root (sudo bash jobs/local_slurm.sh $1)"; }

install_packages() {
  if command -v slurmctld > /dev/null && command -v slurmd > /dev/null && command -v sbatch > /dev/null \
     && command -v munged > /dev/null; then
    return
  fi
  command -v apt-get > /dev/null || die "no slurmctld/slurmd and no apt-get to install them (Debian or Ubuntu only)"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends slurmctld slurmd slurm-client munge > /dev/null
}

write_conf() {
  local mpi_default=$1 host node
  host=$(hostname -s)
  # slurmd -C: "NodeName=HOST CPUs=.. Boards=.. SocketsPerBoard=.. CoresPerSocket=.. ThreadsPerCore=.. RealMemory=.."
  node=$(slurmd -C | head -n 1)
  [[ $node == NodeName=* ]] || die "slurmd -C did not describe this node: $node"
  mkdir -p /etc/slurm "$spool/ctld" "$spool/d" "$logs" "$run"
  cat > "$conf" <<EOF
$mark
ClusterName=sphmpi
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
MpiDefault=$mpi_default
# no cgroups: a container has no cgroup hierarchy of its own to give Slurm
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
StateSaveLocation=$spool/ctld
SlurmdSpoolDir=$spool/d
SlurmctldPidFile=$run/slurmctld.pid
SlurmdPidFile=$run/slurmd.pid
SlurmctldLogFile=$logs/slurmctld.log
SlurmdLogFile=$logs/slurmd.log
# a job's --signal is sent by the controller's timer: check often, so a short test job gets it in time
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=30
MinJobAge=300
$node State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
}

start_daemons() {
  if [ ! -s /etc/munge/munge.key ]; then
    mkdir -p /etc/munge
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
  fi
  chown munge:munge /etc/munge/munge.key 2> /dev/null || true
  chmod 400 /etc/munge/munge.key
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge 2> /dev/null || true
  local i
  if ! munge -n 2> /dev/null | unmunge > /dev/null 2>&1; then
    if id munge > /dev/null 2>&1; then runuser -u munge -- munged --force; else munged --force; fi
    for i in $(seq 1 20); do munge -n 2> /dev/null | unmunge > /dev/null 2>&1 && break; sleep 0.5; done
    munge -n | unmunge > /dev/null || die "munged does not answer (/var/log/munge/munged.log)"
  fi
  pgrep -x slurmctld > /dev/null || slurmctld
  pgrep -x slurmd > /dev/null || slurmd
}

wait_idle() {
  local state deadline=$((SECONDS + 60))
  while [ "$SECONDS" -lt "$deadline" ]; do
    state=$(timeout 10 sinfo -h -o %T 2> /dev/null | head -n 1 || true)
    case "$state" in
      idle|mixed|allocated) echo "local_slurm: node $(hostname -s) is $state"; return 0 ;;
      down*|drain*) scontrol update nodename="$(hostname -s)" state=resume 2> /dev/null || true ;;
    esac
    sleep 1
  done
  tail -n 20 "$logs/slurmctld.log" "$logs/slurmd.log" >&2 || true
  die "the node did not become idle within 60 s (state: ${state:-no answer}); logs above"
}

case "${1:-}" in
  up)
    need_root up
    if [ -e "$conf" ] && ! grep -qF "$mark" "$conf"; then
      die "$conf exists and was not written by this script: not touching a real cluster's configuration"
    fi
    install_packages
    write_conf "${2:-none}"
    start_daemons
    wait_idle
    ;;
  mpi-default)
    need_root mpi-default
    [ -n "${2:-}" ] || die "usage: local_slurm.sh mpi-default none|pmix|pmi2"
    grep -qF "$mark" "$conf" || die "$conf was not written by this script"
    sed -i "s/^MpiDefault=.*/MpiDefault=$2/" "$conf"
    scontrol reconfigure
    wait_idle
    ;;
  down)
    need_root down
    scancel --full --quiet --user="$(id -un)" 2> /dev/null || true
    running() { pgrep -x slurmd > /dev/null || pgrep -x slurmctld > /dev/null; }
    for sig in TERM KILL; do  # a daemon that does not stop in 10 s is killed
      for d in slurmd slurmctld slurmstepd; do pkill "-$sig" -x "$d" 2> /dev/null || true; done
      for i in $(seq 1 20); do running || break 2; sleep 0.5; done
    done
    if running; then die "slurmd or slurmctld did not stop"; fi
    echo "local_slurm: daemons stopped"
    ;;
  status)
    sinfo 2> /dev/null || { echo "local_slurm: no Slurm controller answers" >&2; exit 1; }
    ;;
  *)
    sed -n '2,8p' "$0" >&2
    exit 2
    ;;
esac
