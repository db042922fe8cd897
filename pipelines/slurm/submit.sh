#!/usr/bin/env bash
# Submits a sharded depth-hints run to Slurm: an array job (one shard per task) and a merge job
# that starts once every task has succeeded. Change the settings below, then run ./submit.sh.
# A task stopped by its time limit requeues itself (up to MAX_REQUEUES times) and resumes, so the
# merge runs with no one watching. Re-running submit.sh after a failure only redoes what is
# unfinished: complete shard stores are kept, interrupted shards resume from their journals.
set -euo pipefail

# ---- settings ------------------------------------------------------------------------------
DEPTH_HINTS=${DEPTH_HINTS:-depth-hints}              # the binary (full path if not on PATH)
KITTI_ROOT=${KITTI_ROOT:-/data/kitti_raw}            # holds <date>/<drive>/image_02|03/data
SPLIT=${SPLIT:-splits/eigen_full/all_files.txt}      # '<sequence> <frame> <l|r>' lines
OUT=${OUT:-/scratch/$USER/hints/eigen_full.h5}       # merged store; shards are written beside it
SHARDS=${SHARDS:-64}                                 # array tasks (~735 images each for 46,976)
CPUS=${CPUS:-8}                                      # cores per task
TIME=${TIME:-02:00:00}                               # time limit per task
MAX_REQUEUES=${MAX_REQUEUES:-3}                      # requeues of a task stopped by its limit
ARRAY_THROTTLE=${ARRAY_THROTTLE:-}                   # at most this many tasks at once (empty: no cap)
PARTITION=${PARTITION:-}                             # empty: the cluster's default
EXTRA_GENERATE_ARGS=${EXTRA_GENERATE_ARGS:-}         # e.g. "--size 1024x320"
EXTRA_SBATCH_ARGS=${EXTRA_SBATCH_ARGS:-}             # e.g. "--account=myproject"
# ---------------------------------------------------------------------------------------------

here=$(cd "$(dirname "$0")" && pwd)
logs="$(dirname "$OUT")/logs"
mkdir -p "$logs"
partition=()
[[ -n "$PARTITION" ]] && partition=(--partition="$PARTITION")
export DEPTH_HINTS KITTI_ROOT SPLIT OUT EXTRA_GENERATE_ARGS MAX_REQUEUES

# shellcheck disable=SC2086  # EXTRA_SBATCH_ARGS is a list of options
array_job=$(sbatch --parsable "${partition[@]}" $EXTRA_SBATCH_ARGS \
  --job-name=depth-hints --array="0-$((SHARDS - 1))${ARRAY_THROTTLE:+%$ARRAY_THROTTLE}" \
  --cpus-per-task="$CPUS" --time="$TIME" --signal=USR1@120 --requeue \
  --output="$logs/generate_%A_%a.log" --open-mode=append --export=ALL \
  "$here/generate_shard.sbatch")
# shellcheck disable=SC2086
merge_job=$(sbatch --parsable "${partition[@]}" $EXTRA_SBATCH_ARGS \
  --job-name=depth-hints-merge --dependency="afterok:${array_job%%;*}" --kill-on-invalid-dep=yes \
  --cpus-per-task=1 --time=01:00:00 --output="$logs/merge_%j.log" --export=ALL \
  "$here/merge_shards.sbatch")
echo "submitted array job ${array_job%%;*} ($SHARDS shards) and merge job ${merge_job%%;*}"
echo "logs: $logs; merged store: $OUT"
