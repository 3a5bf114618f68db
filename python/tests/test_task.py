"""The default task (vermis/Worm-v1) is won by locomotion, not vibration:
the book's constructed gait, replayed through gait_action(), beats random
actions by a clear margin, and beats standing still; under v0's reward
(speed alone) random shaking wins, as it did. The task card in the guide's
Python page gives these returns."""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import vermis
import vermis.gym
from conftest import ROOT


def episode_return(version, policy, seed=0):
    """One whole episode of the default scene (20 s, 556 steps)."""
    env = gymnasium.make(f"vermis/Worm-{version}")
    env.reset(seed=seed)
    env.action_space.seed(seed)
    actions = {
        "gait": env.unwrapped.gait_action,
        "random": env.action_space.sample,
        "zero": lambda: np.zeros(env.action_space.shape),
    }[policy]
    total, steps = 0.0, 0
    while True:
        _, reward, terminated, truncated, _ = env.step(actions())
        total, steps = total + reward, steps + 1
        if terminated or truncated:
            assert truncated and steps == 556
            return total


def test_the_book_gait_beats_random_actions_on_worm_v1():
    """Measured: gait 37.69, random −113.40 (seed 0; −89.5 to −113.4 over
    seeds 0-4), zero 0. The gait crawls at 0.324 m/s for 64 W (197 J/m),
    random actions at 1.09 m/s for 324 W (297 J/m): past 250 J/m moving
    costs more than it earns."""
    gait, random, zero = (episode_return("v1", p) for p in ("gait", "random", "zero"))
    assert gait == pytest.approx(37.69, rel=0.01)
    assert random == pytest.approx(-113.40, rel=0.01)
    assert zero == 0.0
    assert gait > random + 100
    assert gait > zero + 30


def test_random_actions_win_worm_v0():
    """v0 is kept as it was: the speed alone, which vibration wins
    (measured: gait 180.08, random 607.84)."""
    gait, random = episode_return("v0", "gait"), episode_return("v0", "random")
    assert gait == pytest.approx(180.08, rel=0.01)
    assert random > 3 * gait


def test_gait_action_replays_the_scenes_own_gait():
    """Following gait_action(), the links have the scene's own gait's
    lengths after every step (a simulation left to its own gait beside it)
    to rounding, and the worm crawls at the book's speed to the actions'
    resolution (measured 0.3239 m/s against the smooth gait's 0.3000 over
    20 s: the lengths are linear between the actions)."""
    scene = vermis.Scene.load(ROOT / "scenes" / "gait_n7_a4.ron")
    scene.set("duration", 2.0)
    env = vermis.gym.WormEnv(scene)
    env.reset(seed=0)
    own = vermis.Simulation(scene)
    lengths = lambda sim: -np.diff(sim.positions[0])
    worst, speeds = 0.0, []
    while True:
        _, _, terminated, truncated, info = env.step(env.gait_action())
        own.step(env._task.frame_skip)
        worst = max(worst, np.max(np.abs(lengths(env.simulation) - lengths(own))))
        speeds.append(info["speed"])
        if terminated or truncated:
            break
    assert worst < 1e-6
    assert np.mean(speeds[28:]) == pytest.approx(0.3, rel=0.1)


def test_the_gear_shifting_controller_beats_random_actions_on_the_hill():
    """vermis/WormHill-v0's baseline is HILLY 1's own climb, its gears
    chosen per cycle by the book's (2.93). Over the first 64 s of the
    climb (measured): the controller 2.43, random actions −68.78 (seed 0).
    Over the whole 128 s the task card gives 23.58 against −52.4."""
    registered = gymnasium.make("vermis/WormHill-v0").unwrapped
    assert registered._task.power_cost == vermis.gym.HILL_POWER_COST
    free, controlled = vermis.gym.hill_scenes()
    for scene in (free, controlled):
        scene.set("duration", 64.0)
    env = vermis.gym.WormEnv(
        free, reward="speed_minus_power", power_cost=vermis.gym.HILL_POWER_COST, baseline_scene=controlled
    )
    baseline = env.baseline_return()
    env.reset(seed=0)
    env.action_space.seed(0)
    random = 0.0
    while True:
        _, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        random += reward
        if terminated or truncated:
            break
    assert baseline == pytest.approx(2.43, rel=0.02)
    assert random == pytest.approx(-68.78, rel=0.02)
    assert baseline > random + 50
