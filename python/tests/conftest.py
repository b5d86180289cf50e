"""Shared fixtures of the granpen Python tests (run by ctest: python/CMakeLists.txt sets
PYTHONPATH to the built module, GRANPEN_SOURCE_DIR and GRANPEN_EXE)."""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("GRANPEN_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
TINY_DEM_CASE = SOURCE_DIR / "cases" / "study" / "tiny_dem.toml"


@pytest.fixture(scope="session")
def granpen_cli():
    """Runs the granpen executable and returns the JSON summary it writes (the C++ answer)."""
    exe = os.environ.get("GRANPEN_EXE")
    if not exe:
        pytest.fail("GRANPEN_EXE is not set (run the tests through ctest)")

    def run(args, tmp_path):
        out = tmp_path / "summary.json"
        subprocess.run([exe, *args, "--json", str(out)], check=True, capture_output=True)
        return json.loads(out.read_text())

    return run
