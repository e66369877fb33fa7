"""The layer table is enforced: ``lint-imports`` passes here and fails on an upward import."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
LINT_IMPORTS = shutil.which("lint-imports") or str(Path(sys.executable).parent / "lint-imports")

pytestmark = pytest.mark.skipif(
    not Path(LINT_IMPORTS).exists(),
    reason="import-linter is not installed (pip install -e '.[dev]')",
)


def lint_imports(project: Path) -> subprocess.CompletedProcess[str]:
    """``lint-imports`` on the project in ``project`` (its pyproject.toml, its src/)."""
    env = {**os.environ, "PYTHONPATH": str(project / "src")}
    return subprocess.run(
        [LINT_IMPORTS, "--config", str(project / "pyproject.toml"), "--no-cache"],
        cwd=project,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )


@pytest.fixture
def scratch(tmp_path: Path) -> Path:
    """A copy of the package and its contracts, to break on purpose."""
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    shutil.copytree(
        ROOT / "src" / "langrobot",
        tmp_path / "src" / "langrobot",
        ignore=shutil.ignore_patterns("__pycache__"),
    )
    return tmp_path


def test_the_layer_contracts_hold(scratch):
    out = lint_imports(scratch)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "broken" in out.stdout and " 0 broken" in out.stdout


def test_an_upward_import_breaks_the_layers_contract(scratch):
    (scratch / "src" / "langrobot" / "world" / "scratch_upward.py").write_text(
        '"""Deliberately wrong: the world model reaching up into the executor."""\n\n'
        "from langrobot.bt import executor  # noqa: F401\n"
    )
    out = lint_imports(scratch)
    assert out.returncode != 0
    report = out.stdout
    assert "Layers, top to bottom (docs/architecture.md) BROKEN" in report
    assert "langrobot.world.scratch_upward -> langrobot.bt" in report


def test_mujoco_outside_the_cell_breaks_its_contract(scratch):
    (scratch / "src" / "langrobot" / "skills" / "scratch_mujoco.py").write_text(
        '"""Deliberately wrong: a skill importing MuJoCo directly."""\n\nimport mujoco  # noqa: F401\n'
    )
    out = lint_imports(scratch)
    assert out.returncode != 0
    assert "Only cell imports MuJoCo BROKEN" in out.stdout
    assert "langrobot.skills.scratch_mujoco -> mujoco" in out.stdout


def test_the_benchmark_extra_anywhere_in_the_package_breaks_its_contract(scratch):
    (scratch / "src" / "langrobot" / "cell" / "scratch_mink.py").write_text(
        '"""Deliberately wrong: the cell needing a benchmark-only package."""\n\n'
        "import mink  # noqa: F401\n"
    )
    out = lint_imports(scratch)
    assert out.returncode != 0
    assert "The package needs no benchmark extra (mink, daqp) BROKEN" in out.stdout
    assert "langrobot.cell.scratch_mink -> mink" in out.stdout
