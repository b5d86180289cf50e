"""The worked example of docs/python.md runs as written (its ```python cells in order, from a
scratch folder that sees the repository's cases/), and the README's one-line check works."""
import os
import pathlib
import re
import subprocess

import granpen
from conftest import SOURCE_DIR


def python_cells(markdown):
    return re.findall(r"^```python\n(.*?)^```", markdown, flags=re.S | re.M)


def test_docs_python_md_cells_run(tmp_path, monkeypatch, capsys):
    cells = python_cells((SOURCE_DIR / "docs" / "python.md").read_text())
    assert len(cells) >= 5
    (tmp_path / "cases").symlink_to(SOURCE_DIR / "cases")
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "docs_python_md"}
    for i, cell in enumerate(cells):
        exec(compile(cell, f"docs/python.md cell {i + 1}", "exec"), namespace)
    out = capsys.readouterr().out
    assert "K_phi = 41.9370" in out  # ANGULAR, phi = 30 deg
    assert "(closed form 18.4011)" in out and "N_q = 18.4011" in out
    assert (tmp_path / "tiny-run" / "force_depth.csv").exists()
    assert "D_TS = 0.600" in out


def test_readme_and_docs_setup_command_imports_the_module(tmp_path):
    # The command as printed, run from a folder whose build/python is this build's module folder.
    module_dir = pathlib.Path(granpen.__file__).parent
    (tmp_path / "build").mkdir()
    (tmp_path / "build" / "python").symlink_to(module_dir)
    for doc in ("README.md", "docs/python.md"):
        lines = [l for l in (SOURCE_DIR / doc).read_text().splitlines()
                 if l.startswith("PYTHONPATH=build/python /usr/bin/python3 -c") and "import granpen" in l]
        assert len(lines) == 1, doc
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        r = subprocess.run(["bash", "-c", lines[0]], cwd=tmp_path, env=env, capture_output=True,
                           text=True)
        assert r.returncode == 0, r.stderr
        assert float(r.stdout) == granpen.model(material="angular", half_angle="30 deg",
                                                radius="28.6 mm")["K_phi"]
