# A throwaway single-host Slurm cluster on 127.0.0.1, sourced by scripts/scale/slurm-demo.
#   cluster_start DIR   writes DIR/slurm.conf, a munge key and socket, state, spool and log folders,
#                       starts munged, slurmctld and slurmd and waits for the node to be idle; exports
#                       SLURM_CONF so sbatch, squeue and scontrol talk to this cluster only.
#   cluster_stop        cancels every job, stops the three daemons (by the PIDs it started) and
#                       leaves DIR in place (its logs). Safe to call twice or after a failed start.
# Nothing outside DIR is read or written (no /etc/slurm, /etc/munge, /run, /var): it runs as root
# in a container without systemd or cgroups (proctrack/linuxproc, task/none), and as any user.

cluster_dir=""
cluster_pids=()

# free_ports N: N TCP ports free on 127.0.0.1 right now.
free_ports() {
  python3 -c 'import socket, sys
socks = [socket.socket() for _ in range(int(sys.argv[1]))]
for s in socks: s.bind(("127.0.0.1", 0))
print(" ".join(str(s.getsockname()[1]) for s in socks))' "$1"
}

cluster_start() {
  cluster_dir=$1
  local d=$cluster_dir host user cpus ctld_port slurmd_port
  mkdir -p "$d"/{state,spool,log,munge}
  chmod 700 "$d/munge"
  host=$(hostname -s)
  user=$(id -un)
  cpus=$(nproc)
  read -r ctld_port slurmd_port < <(free_ports 2)
  head -c 1024 /dev/urandom > "$d/munge/munge.key"
  chmod 400 "$d/munge/munge.key"
  # --force: munged otherwise refuses a socket folder that is not world-executable (ours is private).
  munged --force --key-file="$d/munge/munge.key" --socket="$d/munge/munge.sock" \
    --pid-file="$d/munge/munged.pid" --seed-file="$d/munge/munged.seed" --log-file="$d/log/munged.log"
  cluster_pids+=("$(cat "$d/munge/munged.pid")")
  cat > "$d/slurm.conf" <<CONF
# A one-node cluster for scripts/scale/slurm-demo: everything on 127.0.0.1, everything in $d.
ClusterName=verve-demo
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
# cred_expire: how long a requeued task waits before it starts again (default 120 s; slurmd refuses
# to relaunch a job whose old credential it revoked until then).
AuthInfo=socket=$d/munge/munge.sock,cred_expire=5
CredType=cred/munge
SlurmUser=$user
SlurmdUser=$user
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
# No cgroups or systemd in a CI container: processes tracked by parent PID, no CPU binding.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
# Start tasks as soon as CPUs free up (the defaults batch scheduling for seconds, for big clusters).
SchedulerType=sched/builtin
SchedulerParameters=batch_sched_delay=0,sched_min_interval=100000
KillWait=5
ReturnToService=2
JobRequeue=1
NodeName=verve-node NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$cpus State=UNKNOWN
PartitionName=verve Nodes=verve-node Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$d/slurm.conf"
  slurmctld -D -f "$SLURM_CONF" > "$d/log/slurmctld.out" 2>&1 &
  cluster_pids+=("$!")
  slurmd -D -N verve-node -f "$SLURM_CONF" > "$d/log/slurmd.out" 2>&1 &
  cluster_pids+=("$!")
  local i state=""
  for i in $(seq 1 150); do
    state=$(sinfo -h -n verve-node -o %t 2>/dev/null || true)
    [ "$state" = idle ] && return 0
    sleep 0.2
  done
  echo "slurm-cluster: the node did not come up (state '$state'); logs in $d/log:" >&2
  tail -n 20 "$d"/log/*.log "$d"/log/*.out >&2 || true
  return 1
}

cluster_stop() {
  [ -n "$cluster_dir" ] || return 0
  if [ -n "${SLURM_CONF:-}" ] && [ ${#cluster_pids[@]} -gt 1 ]; then
    scancel --user="$(id -un)" 2>/dev/null || true
    local i
    for i in $(seq 1 50); do
      [ -z "$(squeue -h 2>/dev/null || true)" ] && break
      sleep 0.2
    done
  fi
  # The Slurm daemons together (SIGTERM, 3 s to exit, then SIGKILL: the cluster's state is thrown
  # away), then munged, which they use until they exit.
  local pid i alive
  for pid in "${cluster_pids[@]:1}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for i in $(seq 1 30); do
    alive=0
    for pid in "${cluster_pids[@]:1}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ "$alive" = 0 ] && break
    sleep 0.1
  done
  for pid in "${cluster_pids[@]:1}"; do kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null || true; done
  if [ ${#cluster_pids[@]} -gt 0 ]; then
    kill -TERM "${cluster_pids[0]}" 2>/dev/null || true
  fi
  cluster_pids=()
  cluster_dir=""
}
