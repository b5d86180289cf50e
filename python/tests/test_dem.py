"""granpen.dem_pack / dem_penetrate: the tiny DEM case of the harness's tests
(cases/study/tiny_dem.toml, a few hundred grains, seconds), with a progress callback,
interruption by an exception from the callback and by Ctrl-C (SIGINT), checkpoint and resume."""
import csv
import os
import signal
import threading

import numpy as np
import pytest

import granpen
from conftest import TINY_DEM_CASE

ENGINE_PHASES = {"pack: settle", "pack: relax", "pack: relax after trim", "penetrate"}


@pytest.fixture(scope="module")
def packed(tmp_path_factory):
    out = tmp_path_factory.mktemp("pack")
    calls = []
    r = granpen.dem_pack(TINY_DEM_CASE, out, progress=lambda *a: calls.append(a), threads=1)
    return out, r, calls


@pytest.fixture(scope="module")
def penetrated(packed, tmp_path_factory):
    out = tmp_path_factory.mktemp("penetrate")
    calls = []
    r = granpen.dem_penetrate(TINY_DEM_CASE, packed[1]["layer_file"], out,
                              progress=lambda phase, fraction: calls.append((phase, fraction)))
    return out, r, calls


def test_pack_writes_the_layer_and_reports_progress(packed):
    out, r, calls = packed
    assert r["layer_file"] == str(out / "layer.dump") and (out / "layer.dump").exists()
    assert 100 < r["kept"] < r["inserted"]
    assert 0.45 < r["packing_fraction"] < 0.7
    assert r["free_surface"] == pytest.approx(10e-3, abs=3e-3)  # trimmed at 10 mm
    assert r["steps"] > 1000 and r["summary"]["command"] == "dem pack"
    assert calls[0] == ("pack", 0.0) and calls[-1] == ("pack", 1.0)
    for phase, fraction in calls[1:-1]:
        assert phase in ENGINE_PHASES
        assert fraction is None  # settling ends on a rest criterion, not a step count


def test_penetrate_returns_the_force_depth_arrays(penetrated):
    out, r, calls = penetrated
    depth, force = r["depth"], r["force"]
    assert depth.dtype == np.float64 and depth.shape == force.shape == r["time"].shape
    assert len(depth) >= 10
    assert np.all(np.diff(depth) > 0)
    assert depth[-1] == pytest.approx(3e-3, abs=0.1e-3)  # cone.stop_depth of the case
    assert force[-1] > 0 and force[-1] > force[: len(force) // 2].mean()
    # The arrays are the rows of force_depth.csv.
    with open(out / "force_depth.csv") as f:
        rows = list(csv.DictReader(f))
    np.testing.assert_allclose(depth, [float(x["depth_m"]) for x in rows], rtol=1e-9)
    np.testing.assert_allclose(force, [float(x["F_z_N"]) for x in rows], rtol=1e-9)
    assert calls[0] == ("penetrate", 0.0) and calls[-1] == ("penetrate", 1.0)
    for phase, fraction in calls[1:-1]:
        assert phase == "penetrate" and 0.0 <= fraction <= 1.0


def test_exception_from_progress_stops_with_a_checkpoint_and_resume_finishes(packed, penetrated,
                                                                             tmp_path):
    def stop(phase, fraction):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt) as info:
        granpen.dem_penetrate(TINY_DEM_CASE, packed[1]["layer_file"], tmp_path, progress=stop)
    assert (tmp_path / "checkpoint.bin").exists()
    assert any("resume=" in note for note in getattr(info.value, "__notes__", []))
    # Resumed, the run ends as the uninterrupted one (exact resumption of the engine).
    r = granpen.dem_penetrate(TINY_DEM_CASE, packed[1]["layer_file"], tmp_path, resume=tmp_path)
    np.testing.assert_array_equal(r["depth"], penetrated[1]["depth"])
    np.testing.assert_array_equal(r["force"], penetrated[1]["force"])


def test_ctrl_c_interrupts_the_run(packed, tmp_path):
    # SIGINT 0.3 s into a 6 mm penetration (seconds): the stop hook sees it through
    # PyErr_CheckSignals, the engine writes its checkpoint and the KeyboardInterrupt is raised.
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            granpen.dem_penetrate(TINY_DEM_CASE, packed[1]["layer_file"], tmp_path,
                                  stop_depth="6 mm")
    finally:
        timer.cancel()
    assert (tmp_path / "checkpoint.bin").exists()
    with open(tmp_path / "force_depth.csv") as f:
        rows = list(csv.DictReader(f))
    assert not rows or float(rows[-1]["depth_m"]) < 5.5e-3  # stopped before the end


def test_floor_contact_needs_its_flag(packed, tmp_path):
    # The tiny layer is 10 mm thick with grains up to 3.45 mm: 8 mm reaches the floor.
    with pytest.raises(ValueError, match="allow-floor-contact"):
        granpen.dem_penetrate(TINY_DEM_CASE, packed[1]["layer_file"], tmp_path, stop_depth="8 mm")


def test_bad_arguments(packed, tmp_path):
    with pytest.raises(TypeError):
        granpen.dem_pack(TINY_DEM_CASE, tmp_path, progress=42)
    with pytest.raises(ValueError, match="threads"):
        granpen.dem_pack(TINY_DEM_CASE, tmp_path, threads=-1)
    with pytest.raises(OSError):
        granpen.dem_penetrate(TINY_DEM_CASE, tmp_path / "no_layer.dump", tmp_path)
