"""The Python package's speed, side by side with the Rust session in one run.

    python python/benchmarks/speed.py [--envs 1000] [--seconds 5]

1. The cost of `Simulation.step()` from Python: n calls of step(1) against
   one call of step(n), which is the Rust session's own loop.
2. `WormVectorEnv(n)` of the book's N = 7 worm at dt = 1/60, random
   actions, with the default two physics steps per action and with one,
   against `vermis.run` of the same n worms as one herd scene (the Rust
   session's groups of ten worms, stepped in parallel).
3. Gymnasium's own measures (`gymnasium.utils.performance`) of the
   default task, vermis/Worm-v1 (the book's worm at dt = 1e-3, 36 physics
   steps per action): `benchmark_step` of one WormEnv and
   `benchmark_vector_step` of WormVectorEnv(n), in env steps per second.
"""

import argparse
import pathlib
import time

import numpy as np

import vermis
import vermis.gym

ROOT = pathlib.Path(__file__).resolve().parents[2]
BOOK = ROOT / "scenes" / "gait_n7_a4.ron"


def book(duration, dt=None):
    scene = vermis.Scene.load(BOOK)
    scene.set("duration", duration)
    if dt is not None:
        scene.set("physics.dt", dt)
    return scene


def step_overhead(steps=20_000, repeats=5):
    """Median µs per step: one Rust loop, and a Python loop of step(1)."""
    rust, python = [], []
    for _ in range(repeats):
        sim = vermis.Simulation(book(steps * 1e-3 + 1.0))
        start = time.perf_counter()
        sim.step(steps)
        rust.append((time.perf_counter() - start) / steps * 1e6)
        sim = vermis.Simulation(book(steps * 1e-3 + 1.0))
        start = time.perf_counter()
        for _ in range(steps):
            sim.step()
        python.append((time.perf_counter() - start) / steps * 1e6)
    return float(np.median(rust)), float(np.median(python))


def herd_scene(n, seconds):
    """n copies of the book's worm in one scene at dt = 1/60."""
    text = BOOK.read_text()
    start = text.index("worms: [(") + len("worms: [")
    end = text.index(")],", start) + 1
    worm = text[start:end]
    worms = ",\n".join(worm.replace('name: "spiky"', f'name: "w{i}"') for i in range(n))
    text = text[:start] + worms + text[end:]
    text = text.replace("physics: (dt: 0.001)", "physics: (dt: 0.016666666666666666)")
    text = text.replace("output: (sample_every: 0.01)", "output: (record: Summary)")
    scene = vermis.Scene.from_str(text, "herd.ron")
    scene.set("duration", seconds)
    return scene


def vector_env(n, seconds, frame_skip):
    """The vector env's real-time factor."""
    env = vermis.gym.WormVectorEnv(n, book(seconds + 1.0, dt=1 / 60), frame_skip=frame_skip)
    env.reset(seed=0)
    env.action_space.seed(0)
    k = env.unwrapped._task.frame_skip
    actions = [env.action_space.sample() for _ in range(round(seconds * 60 / k))]
    start = time.perf_counter()
    for a in actions:
        env.step(a)
    return len(actions) * k / 60 / (time.perf_counter() - start), k


def rust_herd(n, seconds):
    """The Rust herd's real-time factor."""
    herd = herd_scene(n, seconds)
    start = time.perf_counter()
    vermis.run(herd)
    return seconds / (time.perf_counter() - start)


def gymnasium_benchmarks(n, seconds):
    """Env steps per second of one WormEnv and of WormVectorEnv(n), as
    Gymnasium's benchmarks count them (autoresets included)."""
    import gymnasium
    from gymnasium.utils.performance import benchmark_step, benchmark_vector_step

    single = benchmark_step(gymnasium.make("vermis/Worm-v1").unwrapped, target_duration=seconds, seed=0)
    vector = gymnasium.make_vec("vermis/Worm-v1", n, vectorization_mode="vector_entry_point")
    return single, benchmark_vector_step(vector, target_duration=seconds, seed=0)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--envs", type=int, default=1000)
    parser.add_argument("--seconds", type=float, default=5.0)
    args = parser.parse_args()
    rust, python = step_overhead()
    print(f"Simulation.step(): Rust loop {rust:.2f} µs/step, Python loop {python:.2f} µs/step, overhead {python - rust:.2f} µs")
    for frame_skip in (None, 1):
        vector, k = vector_env(args.envs, args.seconds, frame_skip)
        print(f"WormVectorEnv({args.envs}) at dt = 1/60, {k} step(s) per action: {vector:.2f}x real time")
    print(f"the Rust herd of {args.envs} (vermis.run): {rust_herd(args.envs, args.seconds):.2f}x real time")
    single, vector = gymnasium_benchmarks(args.envs, args.seconds)
    print(f"gymnasium benchmark_step, WormEnv (Worm-v1): {single:.0f} env steps/s")
    print(f"gymnasium benchmark_vector_step, WormVectorEnv({args.envs}) (Worm-v1): {vector:.0f} env steps/s")


if __name__ == "__main__":
    main()
