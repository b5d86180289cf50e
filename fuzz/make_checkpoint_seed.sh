#!/usr/bin/env bash
# Writes the seed checkpoint of the checkpoint fuzz target (fuzz/corpus/checkpoint/run.ckpt):
# a short penetration of fuzz/data/case20.toml into fuzz/data/layer20.dump by GRANPEN (the
# granpen executable). Re-run after a checkpoint format change (dem/workflow.hpp kCheckpointVersion).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
granpen=${1:?usage: fuzz/make_checkpoint_seed.sh path/to/granpen}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$granpen" dem penetrate "$here/data/case20.toml" --layer "$here/data/layer20.dump" -o "$tmp" --quiet --threads 1
mkdir -p "$here/corpus/checkpoint"
cp "$tmp/checkpoint.bin" "$here/corpus/checkpoint/run.ckpt"
ls -l "$here/corpus/checkpoint/run.ckpt"
