#!/usr/bin/env bash
# The Depth Hints proof: what the hints do to training, in two parts, each training the same
# network with the same resolution, batch and number of steps for every run:
#   1. real  - the 16 KITTI raw pairs of ../shared (both sides) trained on and evaluated on the
#              11 frames with LiDAR: a TRAINING-SET fit (the paper's Figure 1 point).
#   2. synth - a synthetic street (train drive) with hints from `generate`, evaluated on pairs of
#              another street (test drive) against the known depth, overall and on thin
#              structures alone.
# Runs: photometric, depth-hints, and depth-hints trained on the hints of another hole rule
# (depth-hints@confidence, depth-hints@cross-check: generate --holes MODE with its defaults) with
# every seed of SEEDS; depth-hints with confidence-filtered hints (depth-hints_conf:
# --min-hint-confidence MIN_HINT_CONFIDENCE; a run named depth-hints_confN uses N) and with the
# reference trainer's mask (depth-hints_refmask: --mask reference) with the first seed; l_ps and
# l_sum when named in RUNS. The depth-hints hints are generate's defaults (hole rule reference)
# with --keep-confidence. The synthetic training street's hints are also made with the other hole
# rules and scored against its exact disparity (synth/hint_accuracy.json).
# Writes <work>/proof.md (the tables) beside every run's checkpoints and logs; each run is
# evaluated as soon as it is trained, so a cut-short proof keeps what it finished.
#
# Usage: pipelines/train/prove_depth_hints.sh [WORK_DIR]      (default build/proof)
# Settings (environment): DEPTH_HINTS (the binary), SHARED (../shared), SIZE, BATCH,
# REAL_STEPS, SYNTH_STEPS, LR_STEP, THREADS, SYNTH_TRAIN_FRAMES, SYNTH_TEST_FRAMES, SYNTH_SIZE,
# SEEDS, MIN_HINT_CONFIDENCE, RUNS (the run names), SEEDED (the runs made with every seed),
# HINT_MODES (the --holes modes of the depth-hints@MODE runs), PARTS (default "synth real"),
# JOBS (runs at once), STAGES (any of "data train evaluate"). CI runs a smoke version with a few steps:
#   SMOKE=1 pipelines/train/prove_depth_hints.sh build/proof-smoke
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
work="${1:-$repo/build/proof}"
bin="${DEPTH_HINTS:-$repo/build/apps/depth-hints}"
shared="${SHARED:-$repo/../shared}"
if [[ "${SMOKE:-0}" == 1 ]]; then
  : "${REAL_STEPS:=3}" "${SYNTH_STEPS:=9}" "${SYNTH_TRAIN_FRAMES:=4}" "${SYNTH_TEST_FRAMES:=2}"
  : "${SIZE:=192x64}" "${BATCH:=2}" "${SEEDS:=1 2}"
fi
size="${SIZE:-192x64}"
batch="${BATCH:-4}"
seeds="${SEEDS:-1 2 3}"
first_seed="${seeds%% *}"
# 128 drops 8 % of the synthetic street's reference-rule hints (22 % on thin structures); 33, the
# threshold of generate --holes confidence, drops 0.5 % and changes nothing (docs/training.md).
min_confidence="${MIN_HINT_CONFIDENCE:-128}"
# The confidence the measured runs (docs/training.md) were made with: generate's default before
# it became combined-hole (threshold 70), and that signal's confidence-rule threshold.
confidence_options=(--confidence-signal combined)
confidence_rule_options=(--confidence-signal combined --min-confidence 33)
parts="${PARTS:-synth real}"
real_steps="${REAL_STEPS:-600}"
synth_steps="${SYNTH_STEPS:-1200}"
# Torch threads per run and runs at once. On a busy machine one torch thread per run is far
# faster than two (a 2-thread step waits for its slower thread at every operation).
threads="${THREADS:-1}"
jobs="${JOBS:-2}"
lr_step="${LR_STEP:-0}"  # epochs between learning-rate drops; 0: constant (short runs)
synth_train_frames="${SYNTH_TRAIN_FRAMES:-100}"
synth_test_frames="${SYNTH_TEST_FRAMES:-50}"
synth_size="${SYNTH_SIZE:-640x192}"
hint_modes="${HINT_MODES:-confidence cross-check}"
# Run names: a loss, a loss with a suffix for a variant (_refmask, _confN), or depth-hints@MODE
# for hints of another hole rule; ".seedN" for the seeds after the first, of the SEEDED runs only,
# run after every first seed's.
main_runs="photometric depth-hints"
for mode in $hint_modes; do main_runs="$main_runs depth-hints@$mode"; done
runs="${RUNS:-$main_runs depth-hints_refmask depth-hints_conf}"
seeded="${SEEDED:-$main_runs}"
for seed in ${seeds#"$first_seed"}; do
  for run in $runs; do
    [[ " $seeded " == *" $run "* ]] && runs="$runs $run.seed$seed"
  done
done
stages="${STAGES:-data train evaluate}"
[[ -x "$bin" ]] || { echo "prove: no depth-hints binary at $bin (build it, or set DEPTH_HINTS)" >&2; exit 1; }
mkdir -p "$work"
log() { echo "prove: $*" >&2; }
has_stage() { [[ " $stages " == *" $1 "* ]]; }

real_root="$shared/data/kitti_raw"
real_split="$repo/data_manifests/kitti_raw_shared.txt"
synth_train="$work/synth/train"
synth_test="$work/synth/test"

if has_stage data; then
  log "hints of the 16 real pairs"
  "$bin" generate --kitti-root "$real_root" --split "$real_split" --out "$work/real_hints.h5" \
    --size 1024x320 --keep-confidence "${confidence_options[@]}" --quiet \
    > "$work/real_generate.txt"
  for mode in $hint_modes; do
    "$bin" generate --kitti-root "$real_root" --split "$real_split" \
      --out "$work/real_hints@$mode.h5" --size 1024x320 --holes "$mode" --quiet \
      > "$work/real_generate@$mode.txt"
  done
  log "synthetic streets: $synth_train_frames training frames, $synth_test_frames test frames"
  "$bin" sample --out "$synth_train" --frames "$synth_train_frames" --seed 11 --drive 1 \
    --width "${synth_size%x*}" --height "${synth_size#*x}" > /dev/null
  "$bin" sample --out "$synth_test" --frames "$synth_test_frames" --seed 12 --drive 2 \
    --width "${synth_size%x*}" --height "${synth_size#*x}" > /dev/null
  "$bin" generate --kitti-root "$synth_train" --split "$synth_train/split.txt" \
    --out "$work/synth_hints.h5" --size "$synth_size" --keep-confidence \
    "${confidence_options[@]}" --quiet > "$work/synth_generate.txt"
  for mode in $hint_modes; do
    "$bin" generate --kitti-root "$synth_train" --split "$synth_train/split.txt" \
      --out "$work/synth_hints@$mode.h5" --size "$synth_size" --holes "$mode" --quiet \
      > "$work/synth_generate@$mode.txt"
  done
  # The test drive's store only names its images for `evaluate` (its hints are not trained on).
  "$bin" generate --kitti-root "$synth_test" --split "$synth_test/split.txt" \
    --out "$work/synth_test_hints.h5" --size "$synth_size" --quiet > "$work/synth_test_generate.txt"
  # The training street's hints under the other hole rules, only to score them.
  for rule in never-win confidence; do
    rule_options=()
    [[ "$rule" == confidence ]] && rule_options=("${confidence_rule_options[@]}")
    "$bin" generate --kitti-root "$synth_train" --split "$synth_train/split.txt" \
      --out "$work/synth_hints_$rule.h5" --size "$synth_size" --holes "$rule" \
      ${rule_options[@]+"${rule_options[@]}"} --quiet > "$work/synth_generate_$rule.txt"
  done
  mkdir -p "$work/synth"
  mode_stores=()
  for mode in $hint_modes; do mode_stores+=("$mode, trained on=$work/synth_hints@$mode.h5"); done
  /usr/bin/python3 "$repo/pipelines/train/hint_accuracy.py" "$synth_train" \
    "reference=$work/synth_hints.h5" "never-win=$work/synth_hints_never-win.h5" \
    "confidence=$work/synth_hints_confidence.h5" \
    "reference, confidence at least $min_confidence=$work/synth_hints.h5@$min_confidence" \
    ${mode_stores[@]+"${mode_stores[@]}"} \
    > "$work/synth/hint_accuracy.json"
fi

train() {  # part run
  local part=$1 run=$2
  local name="${run%.seed*}" seed="$first_seed" extra=() root split hints steps mode=""
  [[ "$run" == *.seed* ]] && seed="${run##*.seed}"
  [[ "$name" == *@* ]] && mode="@${name#*@}"
  local loss="${name%@*}"
  loss="${loss%_refmask}"
  loss="${loss%_conf*}"
  case "$name" in
    *_refmask) extra=(--mask reference) ;;
    *_conf) extra=(--min-hint-confidence "$min_confidence") ;;
    *_conf[0-9]*) extra=(--min-hint-confidence "${name##*_conf}") ;;
  esac
  if [[ "$part" == real ]]; then
    root="$real_root" split="$real_split" hints="$work/real_hints$mode.h5" steps="$real_steps"
  else
    root="$synth_train" split="$synth_train/split.txt" hints="$work/synth_hints$mode.h5"
    steps="$synth_steps"
  fi
  local out="$work/$part/$run"
  log "train $part $run: $steps steps"
  "$bin" train --kitti-root "$root" --split "$split" --hints "$hints" --out "$out" \
    --loss "$loss" --size "$size" --batch "$batch" --seed "$seed" --epochs 100000 \
    --max-steps "$steps" --lr-step "$lr_step" --threads "$threads" --keep-checkpoints 1 \
    ${extra[@]+"${extra[@]}"} --quiet > "$out.log.txt" 2>&1 || { cat "$out.log.txt" >&2; exit 1; }
}

evaluate() {  # part run
  local part=$1 run=$2
  log "evaluate $part $run"
  if [[ "$part" == real ]]; then
    "$bin" evaluate "$work/real_hints.h5" --kitti-root "$real_root" --quiet \
      --checkpoint "$work/real/$run/last.pt" --json > "$work/real/$run.eval.json"
  else
    "$bin" evaluate "$work/synth_test_hints.h5" --kitti-root "$synth_test" --synthetic-truth \
      --no-crop --quiet --checkpoint "$work/synth/$run/last.pt" --json \
      > "$work/synth/$run.eval.json"
  fi
}

# Every (part, run) is one job, trained then evaluated; JOBS of them run at once.
mkdir -p "$work/real" "$work/synth"
start=$SECONDS
running=0
failed=0
for run in $runs; do
  for part in $parts; do
    if ((running >= jobs)); then
      wait -n || failed=1
      running=$((running - 1))
    fi
    (if has_stage train; then train "$part" "$run"; fi
     if has_stage evaluate; then evaluate "$part" "$run"; fi) &
    running=$((running + 1))
  done
done
while ((running > 0)); do
  wait -n || failed=1
  running=$((running - 1))
done
((failed == 0)) || { log "a run failed (its log is above)"; exit 1; }
log "runs took $(((SECONDS - start) / 60)) min"

if has_stage evaluate; then
  if [[ " $parts " == *" real "* ]]; then
    "$bin" evaluate "$work/real_hints.h5" --kitti-root "$real_root" --json --quiet \
      > "$work/real/hints.eval.json"
    for mode in $hint_modes; do
      "$bin" evaluate "$work/real_hints@$mode.h5" --kitti-root "$real_root" --json --quiet \
        > "$work/real/hints@$mode.eval.json"
    done
  fi
  /usr/bin/python3 "$repo/pipelines/train/proof_tables.py" "$work" $runs > "$work/proof.md"
  cat "$work/proof.md"
fi
