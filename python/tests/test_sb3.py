"""The Stable-Baselines3 adapter: the Rust batch as SB3's VecEnv, step for
step as SB3's own DummyVecEnv of WormEnvs (terminal_observation and
TimeLimit.truncated included). Runs where stable-baselines3 (and torch)
is installed; CI has neither (torch alone is larger than its budget)."""

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

import vermis
import vermis.gym
from conftest import ROOT
from stable_baselines3.common.vec_env import DummyVecEnv
from vermis.sb3 import WormVecEnv

# Episodes of 2-3 s drawn per reset end at different steps in different worms.
OPTIONS = {"randomize": {"worms[0].start": (0.0, 0.5), "duration": (2.0, 3.0)}, "reward": "speed_minus_power"}


def short_book():
    scene = vermis.Scene.load(ROOT / "scenes" / "gait_n7_a4.ron")
    scene.set("duration", 2.0)
    return scene


def same(a, b):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    return np.array_equal(a, b) and np.asarray(a).dtype == np.asarray(b).dtype


def test_the_adapter_steps_as_sb3s_dummy_vec_env():
    n = 3
    ours = WormVecEnv(n, short_book(), **OPTIONS)
    theirs = DummyVecEnv([lambda: vermis.gym.WormEnv(short_book(), **OPTIONS) for _ in range(n)])
    assert ours.seed(11) == theirs.seed(11)
    assert same(ours.reset(), theirs.reset())
    assert same(ours.reset_infos, theirs.reset_infos)
    rng = np.random.default_rng(5)
    truncations = 0
    for _ in range(150):
        actions = rng.uniform(-1, 1, (n, 6))
        got, expected = ours.step(actions), theirs.step(actions)
        assert same(got, expected), (got, expected)
        assert same(ours.reset_infos, theirs.reset_infos)
        truncations += sum(info["TimeLimit.truncated"] for info in got[3])
    assert truncations >= 3, "every worm's episode was cut off at least once"
    assert ours.get_attr("render_mode") == [None] * n
    assert ours.env_is_wrapped(object) == [False] * n


def test_ppo_trains_on_the_adapter():
    """A few updates, to show SB3's algorithms take it (the real training
    run is python/examples/train_ppo.py)."""
    from stable_baselines3 import PPO

    env = WormVecEnv(4, short_book(), reward="speed_minus_power")
    model = PPO("MlpPolicy", env, n_steps=32, batch_size=64, n_epochs=1, seed=0, device="cpu")
    model.learn(256)
    action, _ = model.predict(env.reset(), deterministic=True)
    assert action.shape == (4, 6)
