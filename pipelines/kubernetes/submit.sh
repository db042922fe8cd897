#!/usr/bin/env bash
# Runs generate-job.yaml, waits for every shard, then runs merge-job.yaml (kubectl's current
# context and namespace). Re-running it after a failure only redoes what is unfinished.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
TIMEOUT=${TIMEOUT:-24h}   # how long to wait for the shards

kubectl delete job depth-hints-generate depth-hints-merge --ignore-not-found
kubectl apply -f "$here/generate-job.yaml"
kubectl wait --for=condition=complete job/depth-hints-generate --timeout="$TIMEOUT"
kubectl apply -f "$here/merge-job.yaml"
kubectl wait --for=condition=complete job/depth-hints-merge --timeout=2h
kubectl logs job/depth-hints-merge
