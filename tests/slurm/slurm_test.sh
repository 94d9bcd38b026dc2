#!/usr/bin/env bash
# Integration test of scripts/slurm/ on a real, private, single-node Slurm.
#
#   tests/slurm/slurm_test.sh STEWART_RUN SOURCE_DIR
#
# As root (slurmd runs jobs as their user): installs Debian's slurmctld,
# slurmd, slurm-client and munge when missing; in a fresh temp folder makes a
# munge key, a slurm.conf (its own ports, state, spool, logs, munge socket)
# and starts munged, slurmctld and slurmd in the foreground of background
# jobs (no systemd, nothing under /etc or /run is touched); waits for the node
# to be idle; submits an 8-point sweep as a 4-task array plus its merge job
# through scripts/slurm/submit; waits for the merge (scontrol, 120 s at most);
# checks that every array task completed and that shard I holds exactly the
# points I mod 4; runs the same sweep unsharded and checks with h5py that the
# merged file equals it: the same groups, datasets (dtype, shape, bytes) and
# attributes, /summary included. On exit, always: cancels the jobs, stops the
# daemons it started (by PID) and removes the temp folder.
#
# Fails (exit 1) with the reason and the daemons' logs when anything,
# Slurm included, does not work; it never skips.
set -euo pipefail

[ $# -eq 2 ] || { echo "usage: $0 STEWART_RUN SOURCE_DIR" >&2; exit 2; }
binary=$1
source_dir=$2
submit=$source_dir/scripts/slurm/submit
start=$SECONDS

say() { echo "slurm_test: [$((SECONDS - start))s] $*"; }

tmp=""
munged_pid="" ctld_pid="" slurmd_pid=""

dump_logs() {
  [ -n "$tmp" ] && [ -d "$tmp" ] || return 0
  local f
  for f in "$tmp"/munged.out "$tmp"/slurmctld.log "$tmp"/slurmd.log "$tmp"/out/*.shards/*.out; do
    [ -s "$f" ] || continue
    echo "----- ${f#"$tmp"/} (last 40 lines)"
    tail -n 40 "$f"
  done
}

fail() {
  echo "slurm_test: FAIL: $*" >&2
  dump_logs >&2
  exit 1
}

stop() {  # stop PID NAME: SIGTERM, up to 10 s, then SIGKILL
  local pid=$1 name=$2 i
  [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null || return 0
  kill -TERM "$pid" 2>/dev/null || true
  for ((i = 0; i < 100; i++)); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$pid" 2>/dev/null; then
    echo "slurm_test: $name (pid $pid) ignored SIGTERM; killing it" >&2
    kill -KILL "$pid" 2>/dev/null || true
  fi
  wait "$pid" 2>/dev/null || true
}

cleanup() {
  local rc=$? i jobs
  set +e
  if [ -n "$ctld_pid" ] && kill -0 "$ctld_pid" 2>/dev/null; then
    jobs=$(squeue -h -o %A 2>/dev/null | sort -u)
    if [ -n "$jobs" ]; then
      # shellcheck disable=SC2086
      scancel $jobs 2>/dev/null
      for ((i = 0; i < 100; i++)); do
        [ -z "$(squeue -h -o %A 2>/dev/null)" ] && break
        sleep 0.1
      done
    fi
  fi
  stop "$slurmd_pid" slurmd
  stop "$ctld_pid" slurmctld
  stop "$munged_pid" munged
  [ -n "$tmp" ] && rm -rf "$tmp"
  if [ $rc -eq 0 ]; then say "passed"; fi
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

[ -x "$binary" ] || fail "no stewart-run binary at $binary"
[ -x "$submit" ] || fail "no executable $submit"
"$binary" --help 2>&1 | grep -q -- '--shard' || fail "$binary has no --shard option"
[ "$(id -u)" -eq 0 ] ||
  fail "must run as root: slurmd starts jobs as their user, and the packages may need installing"

# --- packages -----------------------------------------------------------------
packages=(slurmctld slurmd slurm-client munge)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  say "installing ${missing[*]}"
  if ! DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null 2>&1; then
    apt-get update -qq >/dev/null 2>&1 || true
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null ||
      fail "apt-get install ${missing[*]} failed"
  fi
fi
for tool in munged munge slurmctld slurmd sinfo sbatch scontrol squeue scancel; do
  command -v "$tool" >/dev/null || fail "$tool not found after installing ${packages[*]}"
done

# --- a private cluster in a temp folder --------------------------------------
tmp=$(mktemp -d /tmp/stewart-slurm.XXXXXX)
# munged insists that every folder above its socket be searchable by all.
chmod 711 "$tmp"
mkdir -p "$tmp/munge-key" "$tmp/munge-socket" "$tmp/state" "$tmp/spool" "$tmp/out"
chmod 700 "$tmp/munge-key"
chmod 755 "$tmp/munge-socket"
dd if=/dev/urandom of="$tmp/munge-key/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge-key/munge.key"
socket=$tmp/munge-socket/munge.socket

munged -F --key-file="$tmp/munge-key/munge.key" --socket="$socket" \
  --pid-file="$tmp/munge-key/munged.pid" --seed-file="$tmp/munge-key/munged.seed" \
  --log-file="$tmp/munged.log" >"$tmp/munged.out" 2>&1 &
munged_pid=$!
for ((i = 0; i < 100; i++)); do
  [ -S "$socket" ] && break
  kill -0 "$munged_pid" 2>/dev/null || fail "munged exited"
  sleep 0.1
done
munge -S "$socket" -n | unmunge -S "$socket" >/dev/null || fail "munge cannot encode/decode a credential"

# Two free TCP ports on the loopback for slurmctld and slurmd.
read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*(x.getsockname()[1] for x in s))')
node=$(hostname -s)
conf=$tmp/slurm.conf
cat >"$conf" <<EOF
ClusterName=stewarttest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
InactiveLimit=0
MinJobAge=600
KillWait=5
NodeName=$node NodeAddr=127.0.0.1 CPUs=2 RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF

# Only this cluster: nothing inherited from an enclosing Slurm job.
while read -r v; do unset "$v"; done < <(compgen -e | grep -E '^(SLURM|SBATCH|SALLOC|SRUN)_' || true)
export SLURM_CONF=$conf

slurmctld -D -c -f "$conf" >"$tmp/slurmctld.out" 2>&1 &
ctld_pid=$!
slurmd -D -N "$node" -f "$conf" >"$tmp/slurmd.out" 2>&1 &
slurmd_pid=$!

state=""
deadline=$((SECONDS + 30))
while [ $SECONDS -lt $deadline ]; do
  kill -0 "$ctld_pid" 2>/dev/null || { cat "$tmp/slurmctld.out" >&2; fail "slurmctld exited"; }
  kill -0 "$slurmd_pid" 2>/dev/null || { cat "$tmp/slurmd.out" >&2; fail "slurmd exited"; }
  state=$(sinfo -h -N -n "$node" -o %t 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.1
done
[ "$state" = idle ] || fail "node $node not idle after 30 s (sinfo says '${state:-nothing}')"
say "cluster up: node $node idle (slurmctld :$ctld_port, slurmd :$slurmd_port)"

# --- the sweep through scripts/slurm/submit ------------------------------------
spec=$tmp/tiny.yaml
cat >"$spec" <<'EOF'
name: tiny
duration: 0.3
force: {on: 0.1, off: 0.2}
sweep:
  sensors.point_std: [0.0, 0.001, 0.01, 0.05]
  seed: {count: 2}
EOF
merged=$tmp/out/merged.h5
submitted=$(STEWART_RUN=$binary STEWART_KEEP_SHARDS=1 "$submit" "$spec" "$merged" 4) ||
  fail "scripts/slurm/submit failed"
echo "$submitted"
array_job=$(sed -n 's/^array_job=//p' <<<"$submitted")
merge_job=$(sed -n 's/^merge_job=//p' <<<"$submitted")
shards=$(sed -n 's/^shards=//p' <<<"$submitted")
[[ $array_job =~ ^[0-9]+$ && $merge_job =~ ^[0-9]+$ ]] || fail "submit printed no job ids"
[ -d "$shards" ] || fail "submit printed no shard folder"

job_field() {  # job_field JOB FIELD: the field of the job's first record
  scontrol -o show job "$1" 2>/dev/null | head -n1 | grep -o "\b$2=[^ ]*" | head -n1 | cut -d= -f2-
}
merge_state=""
deadline=$((SECONDS + 120))
while [ $SECONDS -lt $deadline ]; do
  merge_state=$(job_field "$merge_job" JobState)
  case $merge_state in
    COMPLETED) break ;;
    FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|BOOT_FAIL|DEADLINE|PREEMPTED)
      scontrol -o show job "$array_job" >&2 || true
      scontrol -o show job "$merge_job" >&2 || true
      fail "merge job $merge_job ended $merge_state ($(job_field "$merge_job" Reason); a failed array task cancels it)" ;;
  esac
  if [ "$(job_field "$merge_job" Reason)" = DependencyNeverSatisfied ]; then
    scontrol -o show job "$array_job" >&2 || true
    fail "merge job $merge_job can never run: an array task failed"
  fi
  sleep 0.5
done
[ "$merge_state" = COMPLETED ] || {
  scontrol -o show job "$array_job" >&2 || true
  scontrol -o show job "$merge_job" >&2 || true
  fail "merge job $merge_job not done after 120 s (state ${merge_state:-unknown})"
}
say "array job $array_job and merge job $merge_job completed"

# Every one of the 4 array tasks ran, each to exit code 0.
tasks=$(scontrol -o show job "$array_job") || fail "scontrol show job $array_job failed"
completed=$(grep -c 'JobState=COMPLETED .*ExitCode=0:0' <<<"$tasks" || true)
[ "$(wc -l <<<"$tasks")" -eq 4 ] && [ "$completed" -eq 4 ] || {
  echo "$tasks" >&2
  fail "array job $array_job: expected 4 tasks COMPLETED with exit code 0, got $completed"
}
[ -f "$merged" ] || fail "merge job completed but wrote no $merged"

# --- the same sweep, unsharded, and the comparison ----------------------------
direct=$tmp/out/direct.h5
"$binary" "$spec" -o "$direct" --quiet || fail "the unsharded run failed (exit $?)"
say "unsharded run done; comparing"

/usr/bin/python3 - "$merged" "$direct" "$shards" 4 8 <<'PY' || fail "merged file differs from the unsharded one (above)"
import math, os, sys
import h5py
import numpy as np

merged_path, direct_path, shards_dir = sys.argv[1:4]
n_shards, n_points = int(sys.argv[4]), int(sys.argv[5])
errors = []

def same(a, b):
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        if a.dtype != b.dtype or a.shape != b.shape:
            return False
        if not a.dtype.hasobject:
            return a.tobytes() == b.tobytes()
        return all(same(x, y) for x, y in zip(a.ravel().tolist(), b.ravel().tolist()))
    if isinstance(a, (tuple, list)) and isinstance(b, (tuple, list)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return type(a) == type(b) and a == b

def walk(f):
    items = {"/": f}
    f.visititems(lambda name, obj: items.__setitem__("/" + name, obj))
    return items

def compare_attrs(path, a, b):
    if sorted(a.attrs) != sorted(b.attrs):
        errors.append(f"{path}: attributes {sorted(a.attrs)} != {sorted(b.attrs)}")
        return
    for k in a.attrs:
        if not same(a.attrs[k], b.attrs[k]):
            errors.append(f"{path}: attribute {k}: {a.attrs[k]!r} != {b.attrs[k]!r}")

with h5py.File(merged_path, "r") as m, h5py.File(direct_path, "r") as d:
    mi, di = walk(m), walk(d)
    if sorted(mi) != sorted(di):
        errors.append(f"objects only in merged: {sorted(set(mi) - set(di))}; "
                      f"only in unsharded: {sorted(set(di) - set(mi))}")
    n_datasets = 0
    for path in sorted(set(mi) & set(di)):
        a, b = mi[path], di[path]
        if isinstance(a, h5py.Dataset) != isinstance(b, h5py.Dataset):
            errors.append(f"{path}: a dataset in one file, a group in the other")
            continue
        compare_attrs(path, a, b)
        if isinstance(a, h5py.Dataset):
            n_datasets += 1
            if a.dtype != b.dtype or a.shape != b.shape:
                errors.append(f"{path}: dtype/shape {a.dtype}{a.shape} != {b.dtype}{b.shape}")
            elif not same(a[()], b[()]):
                errors.append(f"{path}: values differ")
    for i in range(n_points):
        if f"/tiny/{i}" not in mi:
            errors.append(f"merged file lacks the point group /tiny/{i}")
    if "/summary" not in mi:
        errors.append("merged file has no /summary")
    else:
        s = m["summary"]
        rows = [s.shape[0]] if isinstance(s, h5py.Dataset) else \
               [o.shape[0] for o in s.values() if isinstance(o, h5py.Dataset) and o.shape]
        if not rows or any(r != n_points for r in rows):
            errors.append(f"/summary: expected {n_points} rows, got {rows}")
    print(f"compared {len(mi)} objects, {n_datasets} datasets")

# Each shard holds exactly its points: index = shard mod n_shards.
for i in range(n_shards):
    path = os.path.join(shards_dir, f"shard-{i}.h5")
    if not os.path.exists(path):
        errors.append(f"no shard file {path}")
        continue
    with h5py.File(path, "r") as s:
        got = sorted(int(k) for k in s["tiny"].keys()) if "tiny" in s else []
        want = [j for j in range(n_points) if j % n_shards == i]
        if got != want:
            errors.append(f"shard {i} holds points {got}, expected {want}")

for e in errors:
    print("  " + e)
sys.exit(1 if errors else 0)
PY
say "merged == unsharded (every dataset, attribute and /summary); shards hold their points"
