#!/usr/bin/env python3
"""Carries the kept crash inputs of the resume target (fuzz/crashes/resume/) over a change of
the DEM checkpoint envelope (dem/workflow.hpp kCheckpointVersion, the fingerprint): each input's
header (magic, version, fingerprint) is replaced by the header of the fresh seed of the same
command (fuzz/corpus/resume/pack.ckpt or repose.ckpt, written by fuzz/make_checkpoint_seed.sh),
its records and System state are kept byte for byte, and its FNV-1a trailer is recomputed. The
replay (tests/regression/fuzz_replay_test.cpp) then still reaches the records and the state
that once crashed, instead of stopping at the version or the fingerprint.

Run after fuzz/make_checkpoint_seed.sh:  python3 fuzz/reheader_kept_inputs.py
"""
import pathlib
import struct

MAGIC = b"GRANPEN-DEM-CHECKPOINT\0"
HERE = pathlib.Path(__file__).resolve().parent


def fnv1a64(data: bytes) -> int:
    h = 14695981039346656037
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def split(data: bytes):
    """(header bytes, fingerprint text, rest without the trailer) of a checkpoint."""
    if not data.startswith(MAGIC):
        raise ValueError("not a checkpoint")
    at = len(MAGIC) + 4
    (length,) = struct.unpack_from("<Q", data, at)
    at += 8
    fingerprint = data[at:at + length].decode("latin-1")
    return data[:at + length], fingerprint, data[at + length:-8]


def command(fingerprint: str) -> str:
    """pack or repose, from a fingerprint of any version ("pack|..." or "command = dem pack")."""
    first = fingerprint.split("\n", 1)[0]
    if first.startswith("command = dem "):
        return first[len("command = dem "):]
    return first.split("|", 1)[0]


def main() -> None:
    seeds = {}
    for name in ("pack", "repose"):
        header, fingerprint, _ = split((HERE / "corpus" / "resume" / f"{name}.ckpt").read_bytes())
        seeds[command(fingerprint)] = header
    for path in sorted((HERE / "crashes" / "resume").iterdir()):
        data = path.read_bytes()
        _, fingerprint, rest = split(data)
        body = seeds[command(fingerprint)] + rest
        path.write_bytes(body + struct.pack("<Q", fnv1a64(body)))
        print(f"{path.name}: {command(fingerprint)}, {len(data)} -> {len(body) + 8} bytes")


if __name__ == "__main__":
    main()
