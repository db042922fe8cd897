#!/usr/bin/env bash
# pipelines/kubernetes without a cluster: the containers' command lines of generate-job.yaml and
# merge-job.yaml, taken from the manifests, run here once per completion index as an Indexed
# Job's pods would (JOB_COMPLETION_INDEX, DEPTH_HINTS_SHARD_COUNT from the manifest), on the
# synthetic sample with the container paths (/data, /hints) mapped to a scratch folder; the
# merged store must hold exactly the hints of one run.
# Usage: kubernetes_jobs_test.sh DEPTH_HINTS SOURCE_ROOT SCRATCH
set -euo pipefail
binary=${1:?usage: kubernetes_jobs_test.sh DEPTH_HINTS SOURCE_ROOT SCRATCH}
manifests=${2:?}/pipelines/kubernetes
scratch=${3:?}
fail() { echo "kubernetes_jobs_test: $*" >&2; exit 1; }

# The items of the `command:` list of a manifest's container, one per line, unquoted.
command_of() {
  awk '/^ *command:/ { on = 1; next }
       on && /^ *- / { sub(/^ *- /, ""); gsub(/^"|"$/, ""); print; next }
       on { exit }' "$1"
}
# The value of a `key: value` line of a manifest (the first), without comment or quotes.
value_of() {
  sed -nE "s/^ *$2: *\"?([^\" #]+)\"?.*/\\1/p" "$1" | head -n 1
}
# The value of the env entry named $2.
env_of() {
  awk -v name="$2" '$0 ~ "name: " name "$" { getline; sub(/^ *value: */, ""); gsub(/"/, ""); print; exit }' "$1"
}
# Container paths to scratch paths.
mapped() {
  sed -e "s#/data/kitti_raw#$scratch/kitti#g" -e "s#/data/splits/eigen_full/all_files.txt#$scratch/kitti/split.txt#g" \
    -e "s#/hints/#$scratch/hints/#g" -e "s#^depth-hints\$#$binary#" -e "s#depth-hints merge#$binary merge#"
}

rm -rf "$scratch" && mkdir -p "$scratch/hints"
"$binary" sample --out "$scratch/kitti" --frames 7 >/dev/null
small_job=(--quiet --size 256x80 --sweep 1x32,3x32,3x48)   # the tests' small job, for speed

completions=$(value_of "$manifests/generate-job.yaml" completions)
shard_count=$(env_of "$manifests/generate-job.yaml" DEPTH_HINTS_SHARD_COUNT)
[[ -n $completions && $completions == "$shard_count" ]] ||
  fail "completions ($completions) and DEPTH_HINTS_SHARD_COUNT ($shard_count) differ"
mapfile -t generate < <(command_of "$manifests/generate-job.yaml" | mapped)
[[ ${generate[0]} == "$binary" && ${generate[1]} == generate ]] || fail "no generate command: ${generate[*]}"
# Three pods here (a user changes both numbers together, as here): 14 images in 3 shards.
pods=3
for ((index = 0; index < pods; ++index)); do
  JOB_COMPLETION_INDEX=$index DEPTH_HINTS_SHARD_COUNT=$pods "${generate[@]}" "${small_job[@]}" ||
    fail "pod $index: exit $?"
done
ls "$scratch"/hints/eigen_full.shard-*-of-$pods.h5 >/dev/null || fail "no shard stores"

mapfile -t merge < <(command_of "$manifests/merge-job.yaml" | mapped)
[[ ${merge[0]} == sh && ${merge[1]} == -c ]] || fail "merge is not a shell command: ${merge[*]}"
sh -c "${merge[2]}" || fail "merge: exit $?"

# One run, and the hints of both exported: every file equal.
"$binary" generate --shard off --kitti-root "$scratch/kitti" --split "$scratch/kitti/split.txt" \
  --out "$scratch/single.h5" "${small_job[@]}"
"$binary" export --format npy "$scratch/hints/eigen_full.h5" "$scratch/export_merged" >/dev/null
"$binary" export --format npy "$scratch/single.h5" "$scratch/export_single" >/dev/null
hashes() { (cd "$1" && find . -name '*.npy' | sort | xargs sha256sum); }
files=$(hashes "$scratch/export_single" | wc -l)
[[ $files -eq 14 ]] || fail "the single run exported $files hints, not 14 (7 frames, both sides)"
diff <(hashes "$scratch/export_single") <(hashes "$scratch/export_merged") ||
  fail "the merged hints differ from one run's"
echo "kubernetes_jobs_test: $pods pods and the merge made the $files hints of one run"
