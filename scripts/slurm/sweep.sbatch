#!/usr/bin/env bash
# One shard of a stewart-run sweep per Slurm array task.
#
#   sbatch --array=0-$((N-1)) [-c CPUS] scripts/slurm/sweep.sbatch SPEC.yaml OUTDIR
#
# Array task I of N runs the sweep points whose index is I mod N:
#
#   $STEWART_RUN SPEC.yaml --shard I/N -o OUTDIR/shard-I.h5 --jobs $SLURM_CPUS_PER_TASK --quiet
#
# and `stewart-run merge OUT.h5 OUTDIR/shard-0.h5 ... OUTDIR/shard-(N-1).h5`
# then joins the shards into exactly the file the unsharded run would write.
# scripts/slurm/submit does both (the array, then a merge job that depends on
# it): use that unless you want to merge by hand.
#
# The array must be 0..N-1 with step 1 (a %-throttle is fine): the shard index
# is $SLURM_ARRAY_TASK_ID and the shard count $SLURM_ARRAY_TASK_COUNT.
# SPEC.yaml and OUTDIR must be on a file system the compute nodes share.
#
# Environment:
#   STEWART_RUN  the stewart-run binary (an absolute path, visible on the
#                compute nodes); default: the build tree's app/stewart-run
#                next to this script's repository (build/app/stewart-run).
#                sbatch copies this script to the node, so when submitting by
#                hand without STEWART_RUN the repository is found through the
#                job's Command (scontrol show job).
#
# Exit status: that of stewart-run (0 ok, 2 bad input, 3 numerical failure, ...),
# so that afterok dependencies see a failed shard; 2 when the job is not a
# well-formed array task.
#SBATCH --job-name=stewart-sweep
#SBATCH --cpus-per-task=1
set -euo pipefail

die() { echo "sweep.sbatch: $*" >&2; exit 2; }

[ $# -eq 2 ] || die "usage: sbatch --array=0-(N-1) sweep.sbatch SPEC.yaml OUTDIR (got $# arguments)"
spec=$1
outdir=$2

[ -n "${SLURM_ARRAY_TASK_ID:-}" ] && [ -n "${SLURM_ARRAY_TASK_COUNT:-}" ] ||
  die "not an array task: submit with sbatch --array=0-(N-1)"
index=$SLURM_ARRAY_TASK_ID
count=$SLURM_ARRAY_TASK_COUNT
[ "${SLURM_ARRAY_TASK_MIN:-0}" -eq 0 ] && [ "${SLURM_ARRAY_TASK_MAX:-$((count - 1))}" -eq $((count - 1)) ] &&
  [ "${SLURM_ARRAY_TASK_STEP:-1}" -eq 1 ] ||
  die "the array must be 0-$((count - 1)) with step 1, got ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?}:${SLURM_ARRAY_TASK_STEP:-?}"

if [ -z "${STEWART_RUN:-}" ]; then
  # Under sbatch this file is a copy in slurmd's spool; the original path is
  # the job's Command.
  script=${BASH_SOURCE[0]}
  if [ -n "${SLURM_JOB_ID:-}" ]; then
    command=$(scontrol show job "$SLURM_JOB_ID" 2>/dev/null | sed -n 's/^ *Command=\([^ ]*\).*/\1/p' | head -n1)
    [ -n "$command" ] && script=$command
  fi
  STEWART_RUN=$(cd "$(dirname "$script")/../.." && pwd)/build/app/stewart-run
fi
[ -x "$STEWART_RUN" ] || die "stewart-run not found or not executable: $STEWART_RUN (set STEWART_RUN)"
[ -d "$outdir" ] || die "no such output folder: $outdir"

extra=()
# A requeued task overwrites the shard its earlier attempt may have left.
[ "${SLURM_RESTART_COUNT:-0}" -gt 0 ] && extra+=(--force)

exec "$STEWART_RUN" "$spec" --shard "$index/$count" -o "$outdir/shard-$index.h5" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet "${extra[@]}"
