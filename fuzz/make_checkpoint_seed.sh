#!/usr/bin/env bash
# Writes the seed checkpoint of the checkpoint fuzz target (fuzz/corpus/checkpoint/run.ckpt) and
# the seed snapshot of the snapshot target (fuzz/corpus/snapshot/case20_0.5mm.bin): a short
# penetration of fuzz/data/case20.toml into fuzz/data/layer20.dump by GRANPEN (the granpen
# executable), with a snapshot at 0.5 mm. Re-run after a checkpoint or snapshot format change
# (dem/workflow.hpp kCheckpointVersion, dem/snapshot.hpp kSnapshotVersion).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
granpen=${1:?usage: fuzz/make_checkpoint_seed.sh path/to/granpen}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$granpen" dem penetrate "$here/data/case20.toml" --layer "$here/data/layer20.dump" -o "$tmp" --quiet --threads 1 \
  --snapshot-depths 0.5mm
mkdir -p "$here/corpus/checkpoint"
cp "$tmp/checkpoint.bin" "$here/corpus/checkpoint/run.ckpt"
mkdir -p "$here/corpus/snapshot"
cp "$tmp/snapshot_0.500mm.bin" "$here/corpus/snapshot/case20_0.5mm.bin"
ls -l "$here/corpus/checkpoint/run.ckpt" "$here/corpus/snapshot/case20_0.5mm.bin"
