"""vermis.run gives what `vermis run` gives, on every shipped scene."""

import json
import subprocess

import numpy as np
import pytest

import vermis
from conftest import ROOT, shipped_scenes

# Simulated seconds compared at most: a run is the same step for step, so
# the first 60 s of the longest scenes (480 s) show it as well as the whole.
LONGEST = 60.0

# Fields that measure the machine, not the motion.
WALL_CLOCK = ("wall_seconds", "real_time_factor")


def without_wall_clock(report):
    return {k: v for k, v in report.items() if k not in WALL_CLOCK and k != "trajectory"}


@pytest.mark.parametrize("path", shipped_scenes(), ids=lambda p: str(p.relative_to(ROOT / "scenes")))
def test_run_matches_the_command_line(path, cli, tmp_path):
    scene = vermis.Scene.load(path)
    duration = min(scene.duration, LONGEST)
    scene.set("duration", duration)
    # The command runs beside vermis.run (which releases the GIL), each on a core.
    command = subprocess.Popen(
        [cli, "run", str(path), "--duration", repr(duration), "--out", str(tmp_path)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    report = vermis.run(scene)
    _, stderr = command.communicate()
    assert command.returncode == 0, stderr.decode()
    expected = json.loads((tmp_path / "report.json").read_text())
    for ours, theirs in zip(report["worms"], expected["worms"], strict=True):
        for side in ("sim", "theory"):
            assert ours[side]["mean_speed"] == pytest.approx(theirs[side]["mean_speed"], rel=1e-12, abs=1e-12)
    # The same run step for step: everything but the wall clock is equal.
    assert without_wall_clock(report) == without_wall_clock(expected)


def test_trajectory_arrays_are_the_samples():
    scene = vermis.Scene.load(ROOT / "scenes" / "gait_n7_a4.ron")
    scene.set("duration", 3.0)
    trajectory = vermis.run(scene)["trajectory"]
    t = trajectory["t"]
    worm = trajectory["worms"]["spiky"]
    # sample_every 0.01 over 3 s, both ends included.
    assert t.shape == (301,)
    assert np.allclose(np.diff(t), 0.01)
    for column in ("x", "v", "lambda", "theory_x"):
        assert worm[column].shape == (301, 7)
    # The book's worm does not skid: the simulation stays on its theory
    # (measured 7.5e-10).
    assert np.max(np.abs(worm["x"] - worm["theory_x"])) < 2.5e-9
