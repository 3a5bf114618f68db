"""Gymnasium environments: a worm learning to crawl on ground that treats
forward and backward sliding differently (one-way spikes, anisotropic
friction).

- :class:`WormEnv` — one worm; registered as ``vermis/Worm-v0`` when this
  module is imported (``gymnasium.make("vermis.gym:vermis/Worm-v0")``
  imports it for you).
- :class:`WormVectorEnv` — n worms stepped in parallel in Rust, through
  Gymnasium's ``VectorEnv`` API (next-step autoreset).

Actions are the links' rates l̇_j under a kinematic drive, or their input
forces u_j (tension positive) under a dynamic one, normalised to [−1, 1]:
±1 is the largest rate (m/s) or force (N) the scene's own drive gives that
link over a period (``Simulation.action_scale``).
Observations are, for the N points head first, x_i − x_c (m along the
ground, x_c the centre of mass), ẋ_i (m/s) and the modes (0 free, 1
resting, 2 sliding): shape (3 N,). Rewards are the centre's forward speed
over the step, or that speed per actuator power. An episode is truncated at
the scene's duration and terminated by a blow-up.
"""

from __future__ import annotations

import os
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv

from ._vermis import BOOK_WORM, Batch, Scene, Simulation, SimulationError

__all__ = ["WormEnv", "WormVectorEnv"]

REWARDS = ("speed", "efficiency")


class _Task:
    """What a WormEnv and a WormVectorEnv share: the scene, its random
    fields, the spaces, observations and rewards."""

    def __init__(
        self,
        scene: Scene | str | os.PathLike | None,
        action: str,
        reward: str,
        frame_skip: int | None,
        randomize: dict[str, tuple[float, float]] | None,
        power_floor: float,
    ):
        if scene is None:
            scene = Scene.from_str(BOOK_WORM, "book_worm.ron")
        elif isinstance(scene, (str, os.PathLike)):
            scene = Scene.load(scene)
        if len(scene.worms) != 1:
            raise ValueError(f"a worm environment takes a one-worm scene; {scene.name!r} has {len(scene.worms)}")
        if reward not in REWARDS:
            raise ValueError(f"reward: {reward!r} is not one of {REWARDS}")
        if not power_floor > 0:
            raise ValueError(f"power_floor: {power_floor} must be positive (it bounds speed / power)")
        self.scene = scene.copy()
        self.randomize = dict(randomize or {})
        for path, (lo, hi) in self.randomize.items():
            if not lo <= hi:
                raise ValueError(f"randomize[{path!r}]: the range ({lo}, {hi}) is empty")
            # Refused here, not at the first reset: the field must exist and take a number.
            self.scene.copy().set(path, lo)
        probe = Simulation(self.scene)
        kinematic = probe.kinematic[0]
        natural = "rates" if kinematic else "inputs"
        self.kind = natural if action == "auto" else action
        if self.kind != natural:
            raise ValueError(
                f"action: {action!r} does not drive this worm's links; its "
                f"{'kinematic' if kinematic else 'dynamic'} drive takes {natural!r}"
            )
        scale = probe.action_scale[0]
        if not np.all(scale > 0):
            raise ValueError(
                "the scene's own drive gives no scale for the actions (a closed-loop input, or links that never move)"
            )
        self.points = scene.points[0]
        self.dt = probe.dt
        self.frame_skip = frame_skip or self.default_frame_skip(probe)
        if self.frame_skip < 1:
            raise ValueError(f"frame_skip: {frame_skip} must be at least 1")
        self.reward = reward
        self.power_floor = power_floor
        # Normalised, as learning libraries expect: ±1 is the scene's own
        # drive's largest rate or force on that link.
        self.scale = scale
        self.action_space = spaces.Box(-1.0, 1.0, shape=scale.shape, dtype=np.float64)
        n = self.points
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(3 * n,), dtype=np.float64)

    def default_frame_skip(self, probe: Simulation) -> int:
        """Physics steps per action: four actions per gait step T/N (the
        time in which a constructed gait's resting set moves on by one
        point), T the period of the scene's drive."""
        step = probe.drive_period[0] / self.points
        return max(1, round(step / 4 / self.dt))

    def drive(self, actions) -> np.ndarray:
        """Link rates or forces of normalised actions (clipped to ±1)."""
        return np.clip(np.asarray(actions, dtype=np.float64), -1.0, 1.0) * self.scale

    def sample_scene(self, rng: np.random.Generator) -> Scene:
        scene = self.scene.copy()
        for path, (lo, hi) in self.randomize.items():
            scene.set(path, float(rng.uniform(lo, hi)))
        return scene

    def observe(self, x: np.ndarray, v: np.ndarray, modes: np.ndarray) -> np.ndarray:
        """Rows of [x − x_c, ẋ, modes] for (..., points) arrays."""
        centre = x.mean(axis=-1, keepdims=True)
        return np.concatenate([x - centre, v, modes.astype(np.float64)], axis=-1)

    def rewards(self, moved: np.ndarray, work: np.ndarray) -> np.ndarray:
        """Rewards of steps that moved the centres by `moved` for actuator
        work `work`."""
        span = self.frame_skip * self.dt
        speed = moved / span
        if self.reward == "speed":
            return speed
        return speed / np.maximum(np.abs(work) / span, self.power_floor)


class WormEnv(gymnasium.Env):
    """One worm on the scene's ground, its links driven by the agent.

    Args:
        scene: a :class:`vermis.Scene`, a scene file's path, or None for the
            book's seven-point worm on ideal spikes.
        action: "rates" (kinematic drive), "inputs" (dynamic drives) or
            "auto" (the one the scene's drive takes).
        reward: "speed" (the centre's forward speed over the step, m/s) or
            "efficiency" (that speed over the actuator power, clipped below
            at ``power_floor``).
        frame_skip: physics steps per action (default: a quarter of the
            time a link sweeps its stroke at the scene's top rate).
        randomize: ``{path: (lo, hi)}``: scene fields (the sweep's path
            syntax, e.g. ``"worms[0].start"``) drawn uniformly at each reset
            from the environment's seeded generator.
        power_floor: W, the smallest power the efficiency divides by.
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        scene: Scene | str | os.PathLike | None = None,
        action: str = "auto",
        reward: str = "speed",
        frame_skip: int | None = None,
        randomize: dict[str, tuple[float, float]] | None = None,
        power_floor: float = 1e-3,
    ):
        self._task = _Task(scene, action, reward, frame_skip, randomize, power_floor)
        self.action_space = self._task.action_space
        self.observation_space = self._task.observation_space
        self._sim: Simulation | None = None

    @property
    def simulation(self) -> Simulation:
        """The running simulation (after :meth:`reset`)."""
        if self._sim is None:
            raise gymnasium.error.ResetNeeded("call reset() first")
        return self._sim

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        self._sim = Simulation(self._task.sample_scene(self.np_random))
        return self._observation(), {"t": self._sim.t}

    def step(self, action):
        sim = self.simulation
        task = self._task
        drive = task.drive(action)[None, :]
        if task.kind == "rates":
            sim.set_link_rates(drive)
        else:
            sim.set_link_inputs(drive)
        before = sim.positions[0].mean()
        info: dict[str, Any] = {}
        try:
            sim.step(task.frame_skip)
            terminated = False
        except SimulationError as error:
            terminated, info["error"] = True, str(error)
        moved = np.array([sim.positions[0].mean() - before])
        reward = 0.0 if terminated else float(task.rewards(moved, sim.take_work())[0])
        truncated = not terminated and not sim.running
        info["t"] = sim.t
        return self._observation(), reward, terminated, truncated, info

    def _observation(self) -> np.ndarray:
        sim = self.simulation
        return self._task.observe(sim.positions[0], sim.velocities[0], sim.modes[0])


class WormVectorEnv(VectorEnv):
    """``num_envs`` worms stepped in parallel in Rust (every core, without
    the GIL), with Gymnasium's next-step autoreset. Takes WormEnv's
    arguments; sub-environment i is seeded with ``seed + i``, so it runs as
    a WormEnv reset with that seed does.
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int, scene: Scene | str | os.PathLike | None = None, **options: Any):
        if num_envs < 1:
            raise ValueError(f"num_envs: {num_envs} must be at least 1")
        self._task = _Task(
            scene,
            options.pop("action", "auto"),
            options.pop("reward", "speed"),
            options.pop("frame_skip", None),
            options.pop("randomize", None),
            options.pop("power_floor", 1e-3),
        )
        if options:
            raise TypeError(f"unknown options: {sorted(options)}")
        self.num_envs = num_envs
        self.single_action_space = self._task.action_space
        self.single_observation_space = self._task.observation_space
        links = self.single_action_space.shape[0]
        self.action_space = spaces.Box(-1.0, 1.0, shape=(num_envs, links), dtype=np.float64)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(num_envs, 3 * self._task.points), dtype=np.float64)
        self._rngs = [np.random.default_rng() for _ in range(num_envs)]
        self._batch: Batch | None = None
        self._ended = np.zeros(num_envs, dtype=bool)

    def reset(self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed if isinstance(seed, int) else None)
        if seed is not None:
            seeds = [seed + i for i in range(self.num_envs)] if isinstance(seed, int) else list(seed)
            self._rngs = [gymnasium.utils.seeding.np_random(s)[0] for s in seeds]
        self._batch = Batch([self._task.sample_scene(rng) for rng in self._rngs])
        self._ended[:] = False
        return self._observations(), {"t": self._batch.t}

    def step(self, actions):
        if self._batch is None:
            raise gymnasium.error.ResetNeeded("call reset() first")
        batch, task = self._batch, self._task
        restart = np.flatnonzero(self._ended)
        for e in restart:
            batch.reset(int(e), task.sample_scene(self._rngs[e]))
        actions = task.drive(actions)
        before = batch.positions.mean(axis=1)
        batch.step(actions, task.kind, task.frame_skip, skip=self._ended.tolist())
        moved = batch.positions.mean(axis=1) - before
        errors = batch.errors
        terminated = np.array([e is not None for e in errors])
        rewards = np.where(terminated, 0.0, task.rewards(moved, batch.take_work()))
        truncated = ~terminated & ~batch.running
        rewards[self._ended] = 0.0
        terminated[self._ended] = False
        truncated[self._ended] = False
        self._ended = terminated | truncated
        return self._observations(), rewards, terminated, truncated, {"t": batch.t}

    def _observations(self) -> np.ndarray:
        batch = self._batch
        return self._task.observe(batch.positions, batch.velocities, batch.modes)


gymnasium.register(id="vermis/Worm-v0", entry_point="vermis.gym:WormEnv")
