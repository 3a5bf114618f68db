"""The Gymnasium environments: the API checks, determinism, and the vector
env stepping as n single ones."""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import vermis
import vermis.gym
from conftest import ROOT
from gymnasium.utils.env_checker import check_env

RANDOM = {"worms[0].start": (0.0, 0.5), "worms[0].load": (18.0, 22.0)}


def short_book(duration=2.0):
    scene = vermis.Scene.load(ROOT / "scenes" / "gait_n7_a4.ron")
    scene.set("duration", duration)
    return scene


def test_check_env_passes():
    env = vermis.gym.WormEnv(short_book(), randomize=RANDOM)
    check_env(env, skip_render_check=True)


def test_registered_as_worm_v0():
    env = gymnasium.make("vermis/Worm-v0")
    obs, _ = env.reset(seed=0)
    assert obs.shape == (21,)
    assert env.unwrapped.action_space.shape == (6,)


def episode(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    trace = [obs]
    for action in actions:
        obs, reward, terminated, truncated, _ = env.step(action)
        trace.append(np.append(obs, [reward, terminated, truncated]))
        if terminated or truncated:
            break
    return trace


def test_a_seeded_episode_is_the_same_twice():
    env = vermis.gym.WormEnv(short_book(), randomize=RANDOM)
    env.action_space.seed(3)
    actions = [env.action_space.sample() for _ in range(40)]
    first, second = episode(env, 7, actions), episode(env, 7, actions)
    assert len(first) == len(second)
    assert all(np.array_equal(a, b) for a, b in zip(first, second))
    other = episode(env, 8, actions)
    assert not np.array_equal(first[0], other[0]), "the seed moves the start"


def wave_episode(dt):
    """A travelling wave of link rates at the action bound, one episode of
    4 s at time step dt: the largest |x_i − theory| and the mean reward."""
    scene = short_book(4.0)
    scene.set("physics.dt", dt)
    env = vermis.gym.WormEnv(scene)
    env.reset(seed=0)
    span = env.unwrapped._task.frame_skip * dt
    lag = 2 * np.pi / 7 * np.arange(6)
    error, rewards, k = 0.0, [], 0
    while True:
        rates = np.sin(2 * np.pi * k * span - lag)  # ±1: the scene's top rate
        _, reward, terminated, truncated, _ = env.step(rates)
        sim = env.simulation
        error = max(error, np.max(np.abs(sim.positions - sim.theory_positions)))
        rewards.append(reward)
        k += 1
        if terminated or truncated:
            return error, np.mean(rewards), truncated


def test_commanded_rates_follow_their_theory():
    """The theory integrates the central equation of the commanded rates,
    jumps included (the worm skids in 11-18 % of the time): the simulation
    converges to it with the time step (measured 1.2e-2 m at dt = 1e-3,
    8.4e-4 m at 1e-4 over a 1.9 m run)."""
    coarse, speed, truncated = wave_episode(1e-3)
    fine, _, _ = wave_episode(1e-4)
    assert truncated
    assert fine < 2.5e-3
    assert fine < coarse / 5
    # The wave crawls: faster, as it happens, than the scene's own gait (0.3).
    assert speed == pytest.approx(0.4801, rel=1e-3)


def test_the_vector_env_equals_single_envs():
    n = 4
    vector = vermis.gym.WormVectorEnv(n, short_book(), randomize=RANDOM)
    singles = [vermis.gym.WormEnv(short_book(), randomize=RANDOM) for _ in range(n)]
    obs, _ = vector.reset(seed=11)
    single_obs = [env.reset(seed=11 + i)[0] for i, env in enumerate(singles)]
    assert np.array_equal(obs, np.stack(single_obs))
    vector.action_space.seed(5)
    ended = np.zeros(n, dtype=bool)
    for _ in range(70):  # past the 2 s episode's end (56 steps): autoreset included
        actions = vector.action_space.sample()
        obs, rewards, terminated, truncated, _ = vector.step(actions)
        for i, env in enumerate(singles):
            if ended[i]:
                expected = env.reset()[0], 0.0, False, False
            else:
                o, r, te, tr, _ = env.step(actions[i])
                expected = o, r, te, tr
            assert np.array_equal(obs[i], expected[0])
            assert (rewards[i], terminated[i], truncated[i]) == expected[1:]
        ended = terminated | truncated
    assert vector.num_envs == n


def test_a_blow_up_terminates():
    """Pulling an inch-worm's ends together with 10 kN collapses its
    visco-elastic link: the episode terminates and says why."""
    env = vermis.gym.WormEnv(ROOT / "scenes" / "inchworm_mimic.ron")
    env.reset(seed=0)
    env.simulation.set_point_forces(np.array([[-1e4, 1e4]]))
    _, reward, terminated, truncated, info = env.step(np.zeros(1))
    assert terminated and not truncated and reward == 0.0
    assert "collapsed" in info["error"]

