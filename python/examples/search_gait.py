"""Searches an open-loop gait through the Gymnasium environment and compares
it with the scene's own constructed gait.

    python python/examples/search_gait.py [--budget 60] [--seed 0]

The policy is a travelling wave of link rates,
    l̇_j(t) = A r_max sin(2π t / T − j φ)   (an action A sin(…) in [−1, 1]),
each link stopped at its stroke's ends; its parameters (A, T, φ) are found
by random search followed by a (1+1) evolution strategy, each candidate
scored by its mean speed reward over one episode. The baseline is the
constructed gait of the same scene, run on the same ground. The script
prints both, the theory's speed for the best wave (so that a fast gait is
seen to be the model's, not the solver's), and says which is faster. On
ideal spikes nothing ever slides back, so a fast whole-body vibration
ratchets the worm on and it glides (skids) between strokes: far faster
than the constructed gait, which is built never to skid.
"""

import argparse
import pathlib

import numpy as np

import vermis
import vermis.gym

ROOT = pathlib.Path(__file__).resolve().parents[2]
BOUNDS = np.array([[0.2, 1.0], [0.25, 3.0], [0.0, 2 * np.pi]])  # A, T, φ


def scene(duration):
    s = vermis.Scene.load(ROOT / "scenes" / "gait_n7_a4.ron")
    s.set("duration", duration)
    return s


def episode_speed(env, policy):
    """Mean speed reward over the episode after its first second (the
    simulation's report is then the episode's)."""
    env.reset(seed=0)
    dt = env.unwrapped._task.frame_skip * env.unwrapped._task.dt
    rewards, k = [], 0
    while True:
        _, reward, terminated, truncated, _ = env.step(policy(k * dt))
        rewards.append(reward)
        k += 1
        if terminated or truncated:
            break
    settled = int(round(1.0 / dt))
    return float(np.mean(rewards[settled:])) if not terminated else -np.inf


def wave(params, links):
    amplitude, period, lag = params
    j = np.arange(links)
    return lambda t: amplitude * np.sin(2 * np.pi * t / period - j * lag)


def constructed(duration):
    """The scene's own constructed gait: its mean speed over whole periods."""
    return vermis.run(scene(duration))["worms"][0]["sim"]["mean_speed"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--budget", type=int, default=60, help="episodes to spend on the search")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--duration", type=float, default=4.0, help="seconds per episode")
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    env = vermis.gym.WormEnv(scene(args.duration))
    links = env.action_space.shape[0]

    def score(params):
        return episode_speed(env, wave(params, links))

    def draw():
        return BOUNDS[:, 0] + rng.random(3) * (BOUNDS[:, 1] - BOUNDS[:, 0])

    explore = max(1, args.budget // 2)
    best = max((draw() for _ in range(explore)), key=score)
    best_speed, step = score(best), 0.2 * (BOUNDS[:, 1] - BOUNDS[:, 0])
    for _ in range(args.budget - explore):
        candidate = np.clip(best + step * rng.standard_normal(3), BOUNDS[:, 0], BOUNDS[:, 1])
        speed = score(candidate)
        if speed > best_speed:
            best, best_speed, step = candidate, speed, step * 1.5
        else:
            step = step * 0.9
    baseline = constructed(args.duration)
    amplitude, period, lag = best
    print(f"constructed gait (a = 4):  {baseline:.4f} m/s")
    print(f"best wave after {args.budget} episodes: {best_speed:.4f} m/s  (A = {amplitude:.3f}, T = {period:.3f} s, phi = {lag:.3f})")
    episode_speed(env, wave(best, links))
    worm = env.unwrapped.simulation.report()["worms"][0]
    print(
        f"the same rates in the theory: {worm['theory']['mean_speed']:.4f} m/s against the "
        f"simulation's {worm['sim']['mean_speed']:.4f} (whole periods; skidding "
        f"{100 * worm['sim']['skid_fraction']:.0f} % of the time)"
    )
    if best_speed > baseline:
        print(f"the search beats the constructed gait by {100 * (best_speed / baseline - 1):.1f} %")
    else:
        print(f"the search does not beat the constructed gait ({100 * (1 - best_speed / baseline):.1f} % slower)")


if __name__ == "__main__":
    main()
