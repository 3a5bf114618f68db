"""Gymnasium 1.x's conventions: make_vec through the vector entry point,
the three autoreset modes step for step as Gymnasium's own SyncVectorEnv
of single WormEnvs, infos with their masks, rgb_array frames and
check_env in every render mode."""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import vermis
import vermis.gym
from conftest import ROOT
from gymnasium.utils.env_checker import check_env, data_equivalence
from gymnasium.vector import AutoresetMode, SyncVectorEnv

# The duration drawn per reset: episodes of 2-3 s (56-84 steps) end at
# different steps in different sub-environments.
RANDOM = {"worms[0].start": (0.0, 0.5), "duration": (2.0, 3.0)}
OPTIONS = {"randomize": RANDOM, "reward": "speed_minus_power"}


def short_book(duration=2.0):
    scene = vermis.Scene.load(ROOT / "scenes" / "gait_n7_a4.ron")
    scene.set("duration", duration)
    return scene


def test_make_vec_returns_the_rust_vector_env_with_its_kwargs():
    env = gymnasium.make_vec(
        "vermis/Worm-v1",
        3,
        vectorization_mode="vector_entry_point",
        scene=short_book(),
        autoreset_mode="SameStep",
        frame_skip=20,
    )
    assert isinstance(env, vermis.gym.WormVectorEnv) and env.num_envs == 3
    task = env.unwrapped._task
    assert (task.reward, task.frame_skip) == ("speed_minus_power", 20)
    assert env.metadata["autoreset_mode"] is AutoresetMode.SAME_STEP
    obs, _ = env.reset(seed=0)
    assert obs.shape == (3, 21)
    v0 = gymnasium.make_vec("vermis/Worm-v0", 2, vectorization_mode="vector_entry_point")
    assert v0.unwrapped._task.reward == "speed"
    assert v0.metadata["autoreset_mode"] is AutoresetMode.NEXT_STEP


def run_both(mode, steps=150, n=3):
    """Steps a WormVectorEnv and a SyncVectorEnv of WormEnvs side by side
    with the same actions; every step's results must be equal, infos
    included. DISABLED resets the ended ones through a reset_mask."""
    vector = vermis.gym.WormVectorEnv(n, short_book(), autoreset_mode=mode, **OPTIONS)
    sync = SyncVectorEnv(
        [lambda: vermis.gym.WormEnv(short_book(), **OPTIONS) for _ in range(n)],
        autoreset_mode=mode,
    )
    assert vector.metadata["autoreset_mode"] == sync.metadata["autoreset_mode"] == mode
    first, second = vector.reset(seed=11), sync.reset(seed=11)
    assert data_equivalence(first, second, exact=True)
    vector.action_space.seed(5)
    ends = 0
    for _ in range(steps):
        actions = vector.action_space.sample()
        ours, theirs = vector.step(actions), sync.step(actions)
        assert data_equivalence(ours, theirs, exact=True), (ours, theirs)
        ended = ours[2] | ours[3]
        ends += ended.sum()
        if mode == AutoresetMode.DISABLED and ended.any():
            mask = {"reset_mask": ended}
            assert data_equivalence(vector.reset(options=dict(mask)), sync.reset(options=dict(mask)), exact=True)
    return ours, ends


def test_same_step_autoreset_is_sync_vector_envs():
    (obs, _, terminated, truncated, infos), ends = run_both(AutoresetMode.SAME_STEP)
    assert ends >= 3, "every sub-environment's episode ended at least once"


def test_same_step_reports_the_final_observation():
    env = vermis.gym.WormVectorEnv(2, short_book(), autoreset_mode=AutoresetMode.SAME_STEP)
    env.reset(seed=0)
    for _ in range(55):  # 2 s: 56 steps of 36 ms
        _, _, _, truncated, infos = env.step(np.zeros((2, 6)))
        assert not truncated.any() and "final_obs" not in infos
    obs, rewards, _, truncated, infos = env.step(np.full((2, 6), 0.5))
    assert truncated.all() and infos["_final_obs"].all() and infos["_final_info"].all()
    assert infos["final_info"]["t"] == pytest.approx([2.0, 2.0], abs=1e-9)
    assert (infos["t"] == 0.0).all(), "the new episodes begin in the same step"
    assert not np.array_equal(infos["final_obs"][0], obs[0])
    assert (rewards > 0).all()


def test_next_step_autoreset_is_sync_vector_envs():
    _, ends = run_both(AutoresetMode.NEXT_STEP)
    assert ends >= 3


def test_disabled_autoreset_is_sync_vector_envs_with_reset_masks():
    _, ends = run_both(AutoresetMode.DISABLED)
    assert ends >= 3


def test_disabled_autoreset_refuses_to_step_an_ended_episode():
    env = vermis.gym.WormVectorEnv(2, short_book(), autoreset_mode=AutoresetMode.DISABLED)
    env.reset(seed=0)
    while not (ended := np.logical_or(*env.step(np.zeros((2, 6)))[2:4])).any():
        pass
    with pytest.raises(gymnasium.error.ResetNeeded, match=r"sub-environments \[0, 1\] ended"):
        env.step(np.zeros((2, 6)))
    with pytest.raises(ValueError, match="reset_mask"):
        env.reset(options={"reset_mask": [True, False]})
    obs, infos = env.reset(options={"reset_mask": np.array([True, False])})
    assert list(infos["_t"]) == [True, False]
    with pytest.raises(gymnasium.error.ResetNeeded, match=r"\[1\] ended"):
        env.step(np.zeros((2, 6)))


def gait_frames(env, steps):
    env.reset(seed=3)
    frames = [env.render()]
    for _ in range(steps):
        env.step(env.unwrapped.gait_action())
        frames.append(env.render())
    return frames


BACKGROUND = (23, 26, 31)  # the picture's background, as the films' palette has it
RESTING = (77, 217, 115)  # a resting spike's green


def test_rgb_array_frames_are_deterministic_pictures_of_the_worm():
    env = gymnasium.make("vermis/Worm-v1", render_mode="rgb_array", scene=short_book(), render_size=(320, 180))
    assert env.metadata["render_fps"] == pytest.approx(1 / 0.036)
    first, second = gait_frames(env, 10), gait_frames(env, 10)
    assert all(f.shape == (180, 320, 3) and f.dtype == np.uint8 for f in first)
    assert all(np.array_equal(a, b) for a, b in zip(first, second))
    assert not np.array_equal(first[0], first[5]), "the worm moves in the picture"
    pixels = first[5].reshape(-1, 3)
    colours, counts = np.unique(pixels, axis=0, return_counts=True)
    assert tuple(colours[counts.argmax()]) == BACKGROUND
    assert (pixels == RESTING).all(axis=1).sum() > 10, "resting spikes drawn green"
    plain = gymnasium.make("vermis/Worm-v1", scene=short_book())
    plain.reset(seed=3)
    assert plain.render() is None


def test_the_vector_env_renders_each_worm_as_its_single_env():
    vector = vermis.gym.WormVectorEnv(2, short_book(), render_mode="rgb_array", render_size=(160, 90))
    single = vermis.gym.WormEnv(short_book(), render_mode="rgb_array", render_size=(160, 90))
    vector.reset(seed=4)
    single.reset(seed=5)
    actions = np.full((2, 6), 0.3)
    for _ in range(3):
        vector.step(actions)
        single.step(actions[1])
    frames = vector.render()
    assert len(frames) == 2 and np.array_equal(frames[1], single.render())


@pytest.mark.parametrize("render_mode", [None, "rgb_array"])
@pytest.mark.parametrize("version", ["v0", "v1"])
def test_check_env_passes(version, render_mode):
    env = gymnasium.make(f"vermis/Worm-{version}", render_mode=render_mode)
    check_env(env.unwrapped)


def test_check_env_passes_on_the_hill():
    check_env(gymnasium.make("vermis/WormHill-v0", render_mode="rgb_array").unwrapped)


def test_bad_render_arguments_are_refused():
    with pytest.raises(ValueError, match="render_mode: 'human'"):
        vermis.gym.WormEnv(render_mode="human")
    with pytest.raises(ValueError, match="render_size"):
        vermis.gym.WormEnv(render_size=(8, 8))
    with pytest.raises(ValueError, match="autoreset_mode: 'Sometimes'"):
        vermis.gym.WormVectorEnv(2, autoreset_mode="Sometimes")
    with pytest.raises(ValueError, match=r"unknown options \['mask'\]"):
        vermis.gym.WormEnv().reset(options={"mask": 1})
    with pytest.raises(ValueError, match=r"unknown options \['mask'\]"):
        vermis.gym.WormVectorEnv(2).reset(options={"mask": 1})
