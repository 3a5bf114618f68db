"""The examples run (small budgets), and say what they found."""

import subprocess
import sys

import pytest

from conftest import ROOT

EXAMPLES = ROOT / "python" / "examples"


def test_against_theory_plots(tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "plot.png"
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / "against_theory.py"), "--out", str(out)],
        check=True,
        capture_output=True,
        text=True,
    )
    assert out.stat().st_size > 10_000
    assert "theory 0.300000 m/s" in done.stdout


def test_search_reports_against_the_constructed_gait():
    pytest.importorskip("gymnasium")
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / "search_gait.py"), "--budget", "6", "--duration", "2.5"],
        check=True,
        capture_output=True,
        text=True,
    )
    assert "constructed gait (a = 4):  0.3" in done.stdout
    assert ("beats" in done.stdout) != ("does not beat" in done.stdout)


def test_record_video_writes_the_gaits_video(tmp_path):
    """RecordVideo needs moviepy, which CI does not install; the frames
    themselves are tested in test_gym_conventions.py."""
    pytest.importorskip("gymnasium")
    pytest.importorskip("moviepy")
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / "record_video.py"), "--out", str(tmp_path), "--seconds", "2"],
        check=True,
        capture_output=True,
        text=True,
    )
    video = tmp_path / "book-gait-episode-0.mp4"
    assert video.stat().st_size > 10_000
    assert "the book's gait earned" in done.stdout


def test_train_ppo_draws_its_learning_curve(tmp_path):
    """A tiny budget where stable-baselines3 is installed (not in CI); the
    real run's numbers are in the guide's Python page."""
    pytest.importorskip("stable_baselines3")
    pytest.importorskip("matplotlib")
    out = tmp_path / "ppo.png"
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / "train_ppo.py"), "--timesteps", "1024", "--envs", "2", "--every", "512", "--out", str(out)],
        check=True,
        capture_output=True,
        text=True,
    )
    assert out.stat().st_size > 10_000
    assert "the book's gait (gait_action): 37.69" in done.stdout
    verdict = done.stdout.splitlines()[-2]
    assert verdict.startswith("PPO after") and (" beats " in verdict) != ("does not beat" in verdict)
