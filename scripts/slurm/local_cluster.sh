#!/usr/bin/env bash
# A one-node Slurm cluster on this machine (Debian's slurm-wlm and munge; as root), to try the
# Slurm path of fel_sim studies before a real cluster, and for the Slurm test. Everything it
# writes (munge key and socket, slurm.conf from scripts/slurm/slurm.conf.in, the daemons' state,
# pid and log files) stays under DIR; the daemons listen on free ports, so two clusters can run
# side by side.
#
#   scripts/slurm/local_cluster.sh start DIR   # starts munged, slurmctld, slurmd; waits for the node
#   export SLURM_CONF=DIR/slurm.conf           # then sbatch, squeue, scripts/slurm/submit.sh use it
#   scripts/slurm/local_cluster.sh stop DIR    # stops the three daemons
#
# Exit status of start: 0 up; 3 cannot start here (not root, or Slurm / munge not installed);
# 1 a daemon failed (see DIR/log/ and DIR/munge/munged.log).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
[ $# -eq 2 ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }
cmd=$1
dir="$(realpath -m "$2")"
conf="${dir}/slurm.conf"

free_port() { /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }

# Waits up to $1 seconds for the command "${@:2}" to succeed.
wait_for() {
  local limit=$1; shift
  local end=$((SECONDS + limit))
  until "$@" >/dev/null 2>&1; do
    [ "${SECONDS}" -lt "${end}" ] || return 1
    sleep 0.2
  done
}

# A process is alive when it exists and is not a zombie (a daemon whose parent is gone may stay
# a zombie where PID 1 does not reap, as in containers).
running() { [ -r "/proc/$1/stat" ] && ! awk '{exit ($3 == "Z") ? 0 : 1}' "/proc/$1/stat" 2>/dev/null; }
node_up() { SLURM_CONF="${conf}" sinfo -h -N -o %t | grep -qE '^(idle|mix|alloc)'; }

gone() { ! running "$1"; }

# The pid in pid file $1, or nothing (a daemon removes its pid file when it exits).
pid_of() { cat "$1" 2>/dev/null || true; }

# Ends process $1 (if any): waits $2 seconds (it was asked to stop), then TERM, then KILL.
end_process() {
  [ -n "$1" ] || return 0
  wait_for "$2" gone "$1" && return 0
  kill "$1" 2>/dev/null || true
  wait_for 10 gone "$1" || kill -9 "$1" 2>/dev/null || true
}

# The pids are read before the shutdown: the daemons delete their pid files on the way out.
stop() {
  local ctld slurmd munged
  ctld="$(pid_of "${dir}/slurmctld.pid")"
  slurmd="$(pid_of "${dir}/slurmd.pid")"
  munged="$(pid_of "${dir}/munge/munged.pid")"
  if [ -f "${conf}" ] && { { [ -n "${ctld}" ] && running "${ctld}"; } || { [ -n "${slurmd}" ] && running "${slurmd}"; }; }; then
    SLURM_CONF="${conf}" scontrol shutdown >/dev/null 2>&1 || true
  fi
  end_process "${ctld}" 20
  end_process "${slurmd}" 20
  end_process "${munged}" 0
}

case "${cmd}" in
  start)
    if [ "$(id -u)" -ne 0 ]; then echo "local_cluster: the daemons run as root (this is uid $(id -u))" >&2; exit 3; fi
    for b in munged slurmctld slurmd sinfo scontrol sbatch; do
      command -v "$b" >/dev/null || { echo "local_cluster: $b is not installed (apt-get install slurm-wlm munge; scripts/install_deps.sh does it)" >&2; exit 3; }
    done
    mkdir -p "${dir}/munge" "${dir}/spool/ctld" "${dir}/spool/d" "${dir}/log"
    chmod 755 "${dir}" "${dir}/munge"  # munged wants its socket directory searchable by all
    if [ ! -f "${dir}/munge/munge.key" ]; then
      dd if=/dev/urandom of="${dir}/munge/munge.key" bs=1024 count=1 status=none
      chmod 400 "${dir}/munge/munge.key"
    fi
    munged --key-file="${dir}/munge/munge.key" --socket="${dir}/munge/munge.sock" \
      --pid-file="${dir}/munge/munged.pid" --log-file="${dir}/munge/munged.log" \
      --seed-file="${dir}/munge/munged.seed" \
      || { echo "local_cluster: munged failed, see ${dir}/munge/munged.log" >&2; exit 1; }
    sed -e "s|@DIR@|${dir}|g" -e "s|@HOST@|$(hostname -s)|g" -e "s|@CPUS@|$(nproc)|g" \
        -e "s|@CTLD_PORT@|$(free_port)|g" -e "s|@SLURMD_PORT@|$(free_port)|g" \
        "${here}/slurm.conf.in" > "${conf}"
    slurmctld -f "${conf}" || { stop; echo "local_cluster: slurmctld failed, see ${dir}/log/slurmctld.log" >&2; exit 1; }
    slurmd -f "${conf}" -N fel-node || { stop; echo "local_cluster: slurmd failed, see ${dir}/log/slurmd.log" >&2; exit 1; }
    if ! wait_for 60 node_up; then
      stop
      echo "local_cluster: the node did not come up within 60 s, see ${dir}/log/" >&2
      exit 1
    fi
    echo "local_cluster: up ($(nproc) CPUs); export SLURM_CONF=${conf}"
    ;;
  stop)
    stop
    echo "local_cluster: stopped (${dir})"
    ;;
  *)
    echo "usage: $0 start|stop DIR" >&2
    exit 2
    ;;
esac
