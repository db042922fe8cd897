#!/usr/bin/env bash
# One array task of submit.sh: makes shard SLURM_ARRAY_TASK_ID of the split list (generate takes
# its shard from the array's environment). Exit 0 when the shard store is complete, even when
# some images failed (they are listed in the store and its summary), so that the merge starts.
# Stopped before its time limit (--signal=USR1: generate exits 75), the task requeues itself and
# resumes from its journal, at most MAX_REQUEUES times; then it fails and the merge is cancelled.
set -uo pipefail

# Since Slurm 22.05 a step no longer inherits --cpus-per-task from sbatch: without this, a
# cluster that binds tasks to cores would run all of the step's threads on one core.
[[ -n ${SLURM_CPUS_PER_TASK:-} ]] && export SRUN_CPUS_PER_TASK=$SLURM_CPUS_PER_TASK

# shellcheck disable=SC2086  # EXTRA_GENERATE_ARGS is a list of options
srun "$DEPTH_HINTS" generate --kitti-root "$KITTI_ROOT" --split "$SPLIT" --out "$OUT" \
  --threads "${SLURM_CPUS_PER_TASK:-0}" $EXTRA_GENERATE_ARGS
status=$?
if [[ $status -eq 3 ]]; then
  echo "depth-hints: some images failed; they are named in the shard's summary JSON"
  status=0
elif [[ $status -eq 75 ]]; then
  requeues=${SLURM_RESTART_COUNT:-0}
  if ((requeues < ${MAX_REQUEUES:-3})); then
    echo "depth-hints: stopped before the time limit; requeueing job $SLURM_JOB_ID" \
      "(requeue $((requeues + 1)) of at most ${MAX_REQUEUES:-3}); it resumes from its journal"
    scontrol requeue "$SLURM_JOB_ID" && exit 0
    echo "depth-hints: scontrol requeue failed; run submit.sh again to resume"
  else
    echo "depth-hints: stopped again after $requeues requeues (MAX_REQUEUES); raise TIME or" \
      "SHARDS, or run submit.sh again to resume"
  fi
fi
exit $status
