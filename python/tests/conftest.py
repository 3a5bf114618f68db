"""Shared fixtures: the repository's scenes and its `vermis` command."""

import os
import pathlib
import shutil

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"


def shipped_scenes():
    """Every scene file the repository ships (profiles are data, not scenes)."""
    return sorted(p for p in SCENES.rglob("*.ron") if "profiles" not in p.parts)


@pytest.fixture(scope="session")
def cli():
    """The `vermis` command the Rust build made (VERMIS_BIN overrides)."""
    path = os.environ.get("VERMIS_BIN") or shutil.which("vermis") or str(ROOT / "target" / "release" / "vermis")
    if not pathlib.Path(path).exists():
        pytest.fail(f"no vermis command at {path}: build it (cargo build --release) or set VERMIS_BIN")
    return path
