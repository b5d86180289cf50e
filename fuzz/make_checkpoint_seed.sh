#!/usr/bin/env bash
# Writes the seed checkpoint of the checkpoint fuzz target (fuzz/corpus/checkpoint/run.ckpt) and
# the seed snapshot of the snapshot target (fuzz/corpus/snapshot/case20_0.5mm.bin): a short
# penetration of fuzz/data/case20.toml into fuzz/data/layer20.dump by GRANPEN (the granpen
# executable), with a snapshot at 0.5 mm; and the seeds of the resume target
# (fuzz/corpus/resume/pack.ckpt, repose.ckpt): the last checkpoints of `dem pack` on
# fuzz/data/pack_tiny.toml and `dem repose` on fuzz/data/repose_tiny.toml, and
# repose_midpour.ckpt, one from the middle of the pour. Re-run after a checkpoint or snapshot format change
# (dem/workflow.hpp kCheckpointVersion, dem/snapshot.hpp kSnapshotVersion); the kept crash inputs
# of the resume target then get the new seeds' headers (fuzz/reheader_kept_inputs.py).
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
mkdir -p "$tmp/pack" "$tmp/repose" "$here/corpus/resume"
"$granpen" dem pack "$here/data/pack_tiny.toml" -o "$tmp/pack" --quiet --threads 1
"$granpen" dem repose "$here/data/repose_tiny.toml" -o "$tmp/repose" --quiet --threads 1
# A mid-pour repose checkpoint too (the pour counters and generator state half-way): the run
# is interrupted (SIGINT) 0.3 s in, about 7 000 of its 57 000 steps on this machine; any state
# before the last grain is poured serves (tests/regression/fuzz_replay_test.cpp checks it).
mkdir -p "$tmp/midpour"
"$granpen" dem repose "$here/data/repose_tiny.toml" -o "$tmp/midpour" --quiet --threads 1 &
pid=$!
sleep 0.3
kill -INT "$pid" 2>/dev/null || true  # (if it already ended, the seed is not mid-pour: the replay test says so)
wait "$pid" || [ $? -eq 130 ]
cp "$tmp/midpour/checkpoint.bin" "$here/corpus/resume/repose_midpour.ckpt"
cp "$tmp/pack/checkpoint.bin" "$here/corpus/resume/pack.ckpt"
cp "$tmp/repose/checkpoint.bin" "$here/corpus/resume/repose.ckpt"
ls -l "$here/corpus/checkpoint/run.ckpt" "$here/corpus/snapshot/case20_0.5mm.bin" "$here"/corpus/resume/*.ckpt
python3 "$here/reheader_kept_inputs.py"
