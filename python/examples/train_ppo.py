"""Stable-Baselines3's PPO on the default task (vermis/Worm-v1) through
the Rust batch (vermis.sb3.WormVecEnv), against the book's gait.

    python python/examples/train_ppo.py [--timesteps 300000] [--envs 16] [--out ppo.png]

Every --every steps the deterministic policy plays one whole episode of a
single WormEnv; the learning curve of those returns is drawn beside the
returns of gait_action() and of zero actions, with the wall time. Needs
stable-baselines3 (and torch) and matplotlib.
"""

import argparse
import pathlib
import time

import gymnasium
import numpy as np
import torch
import vermis.gym
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from vermis.sb3 import WormVecEnv


def episode(env, policy) -> tuple[float, float, float]:
    """One whole episode's return, mean speed (m/s) and mean power (W)."""
    obs, _ = env.reset(seed=0)
    total, speed, power, steps = 0.0, 0.0, 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total, speed, power, steps = total + reward, speed + info["speed"], power + info["power"], steps + 1
        if terminated or truncated:
            return total, speed / steps, power / steps


def episode_return(env, policy) -> float:
    return episode(env, policy)[0]


class Curve(BaseCallback):
    """The deterministic policy's return every `every` steps."""

    def __init__(self, every: int):
        super().__init__()
        self.every, self.next = every, 0
        self.env = gymnasium.make("vermis/Worm-v1").unwrapped
        self.points: list[tuple[int, float, float]] = []
        self.start = time.perf_counter()

    def _on_step(self) -> bool:
        if self.num_timesteps >= self.next:
            score = episode_return(self.env, lambda obs: self.model.predict(obs, deterministic=True)[0])
            self.points.append((self.num_timesteps, score, time.perf_counter() - self.start))
            print(f"{self.num_timesteps:>8} steps  {self.points[-1][2]:6.0f} s  return {score:8.2f}", flush=True)
            self.next += self.every
        return True


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timesteps", type=int, default=300_000)
    parser.add_argument("--envs", type=int, default=16)
    parser.add_argument("--every", type=int, default=20_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=1, help="torch's threads (the worms step on every core)")
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("ppo.png"))
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    single = gymnasium.make("vermis/Worm-v1").unwrapped
    gait, gait_speed, gait_power = episode(single, lambda obs: single.gait_action())
    zero = episode_return(single, lambda obs: np.zeros(single.action_space.shape))
    print(f"the book's gait (gait_action): {gait:.2f} at {gait_speed:.3f} m/s for {gait_power:.1f} W; zero actions: {zero:.2f}")
    env = WormVecEnv(args.envs, reward="speed_minus_power")
    env.seed(args.seed)
    model = PPO(
        "MlpPolicy",
        env,
        n_steps=256,
        batch_size=512,
        gamma=0.99,
        policy_kwargs={"log_std_init": -1.0},
        seed=args.seed,
        device="cpu",
        verbose=0,
    )
    curve = Curve(args.every)
    model.learn(args.timesteps, callback=curve)
    final, speed, power = episode(single, lambda obs: model.predict(obs, deterministic=True)[0])
    wall = time.perf_counter() - curve.start
    curve.points.append((model.num_timesteps, final, wall))
    print(f"PPO's policy crawls at {speed:.3f} m/s for {power:.1f} W ({power / max(speed, 1e-9):.0f} J/m)")
    verdict = "beats" if final > gait else "does not beat"
    print(f"PPO after {model.num_timesteps} steps ({wall:.0f} s): return {final:.2f}, {verdict} the gait's {gait:.2f}")
    plot(curve.points, gait, zero, wall, args)


def plot(points, gait, zero, wall, args):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    steps, returns, _ = zip(*points)
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(steps, returns, marker="o", label="PPO (deterministic policy, one episode)")
    ax.axhline(gait, color="green", linestyle="--", label=f"the book's gait, gait_action(): {gait:.1f}")
    ax.axhline(zero, color="grey", linestyle=":", label="zero actions: 0")
    ax.set_xlabel("environment steps")
    ax.set_ylabel("return (vermis/Worm-v1, 556 steps)")
    ax.set_title(f"PPO, {args.envs} worms, {wall / 60:.0f} min wall time on 2 cores")
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
