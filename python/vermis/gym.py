"""Gymnasium environments: a worm learning to crawl on ground that treats
forward and backward sliding differently (one-way spikes, anisotropic
friction).

- :class:`WormEnv` — one worm. Registered (when this module is imported;
  ``gymnasium.make("vermis.gym:vermis/Worm-v1")`` imports it for you) as
  ``vermis/Worm-v1``, the default task: forward speed minus the actuators'
  power (the task card in the guide's Python page); ``vermis/Worm-v0``,
  forward speed alone (kept as it was; random shaking wins it); and
  ``vermis/WormHill-v0``, HILLY 1's hill climb (:func:`hill_env`), with the
  gear-shifting controller's climb as its baseline.
- :class:`WormVectorEnv` — n worms stepped in parallel in Rust, through
  Gymnasium's ``VectorEnv`` API, with every autoreset mode; what
  ``gymnasium.make_vec(id, n, vectorization_mode="vector_entry_point")``
  returns.

Actions are the links' rates l̇_j under a kinematic drive, or their input
forces u_j (tension positive) under a dynamic one, normalised to [−1, 1]:
±1 is the largest rate (m/s) or force (N) the scene's own drive gives that
link over a period (``Simulation.action_scale``).
Observations are, for the N points head first, x_i − x_c (m along the
ground, x_c the centre of mass), ẋ_i (m/s) and the modes (0 free, 1
resting, 2 sliding): shape (3 N,). An episode is truncated at the scene's
duration and terminated by a blow-up. ``render_mode="rgb_array"`` draws the
worm as ``vermis run --animate`` does.
"""

from __future__ import annotations

import os
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv

from ._vermis import BOOK_WORM, HILL_CLIMB, Batch, Scene, Simulation, SimulationError

__all__ = ["WormEnv", "WormVectorEnv", "POWER_COST", "HILL_POWER_COST", "RENDER_SIZE", "hill_scenes", "hill_env", "hill_vector_env"]

REWARDS = ("speed", "efficiency", "speed_minus_power")
#: m/J: the weight of the actuators' power in ``speed_minus_power`` (Worm-v1).
#: Moving pays while it costs less than 1 / POWER_COST = 250 J per metre;
#: the book worm's load alone takes 139 J/m, its constructed gait spends
#: 197 J/m and uniform random actions 303 J/m (the task card).
POWER_COST = 0.004
#: m/J: the power's weight on the hill (WormHill-v0), where no load pulls
#: back and climbing costs far less: moving pays below 33 J per metre; the
#: gear-shifting controller spends 25 J/m, random actions 46 J/m.
HILL_POWER_COST = 0.03
#: (width, height) of a rendered frame, pixels.
RENDER_SIZE = (640, 360)
RENDER_MODES = ["rgb_array"]


class _Task:
    """What a WormEnv and a WormVectorEnv share: the scene, its random
    fields, the spaces, observations, rewards and frames."""

    def __init__(
        self,
        scene: Scene | str | os.PathLike | None,
        action: str,
        reward: str,
        frame_skip: int | None,
        randomize: dict[str, tuple[float, float]] | None,
        power_floor: float,
        power_cost: float,
        render_mode: str | None,
        render_size: tuple[int, int],
        baseline_scene: Scene | None,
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
        if not (np.isfinite(power_cost) and power_cost >= 0):
            raise ValueError(f"power_cost: {power_cost} must be a finite number ≥ 0 (m/J)")
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise ValueError(f"render_mode: {render_mode!r} is not one of {RENDER_MODES} or None")
        width, height = render_size
        if not (16 <= width <= 4096 and 16 <= height <= 4096):
            raise ValueError(f"render_size: {render_size}; width and height must be from 16 to 4096 pixels")
        self.render_mode, self.render_size = render_mode, (int(width), int(height))
        self.scene = scene.copy()
        self.baseline_scene = (baseline_scene or scene).copy()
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
        self.span = self.frame_skip * self.dt
        self.reward = reward
        self.power_floor = power_floor
        self.power_cost = power_cost
        # Normalised, as learning libraries expect: ±1 is the scene's own
        # drive's largest rate or force on that link.
        self.scale = scale
        self.action_space = spaces.Box(-1.0, 1.0, shape=scale.shape, dtype=np.float64)
        n = self.points
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(3 * n,), dtype=np.float64)

    def metadata(self, base: dict[str, Any]) -> dict[str, Any]:
        """An env's metadata: a frame per action, so a video plays in real time."""
        return {**base, "render_modes": list(RENDER_MODES), "render_fps": 1.0 / self.span}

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

    def outcome(self, moved: np.ndarray, work: np.ndarray, energy: np.ndarray):
        """Rewards, forward speeds (m/s) and actuator powers (W, Σ_j |μ_j l̇_j|)
        of steps that moved the centres by `moved` for actuator work `work`
        and energy `energy`."""
        speed = moved / self.span
        power = energy / self.span
        if self.reward == "speed":
            reward = speed
        elif self.reward == "efficiency":
            reward = speed / np.maximum(np.abs(work) / self.span, self.power_floor)
        else:
            reward = speed - self.power_cost * power
        return reward, speed, power


def _task(scene, options: dict[str, Any]) -> _Task:
    """A task of WormEnv's keyword arguments, refusing unknown ones."""
    task = _Task(
        scene,
        options.pop("action", "auto"),
        options.pop("reward", "speed"),
        options.pop("frame_skip", None),
        options.pop("randomize", None),
        options.pop("power_floor", 1e-3),
        options.pop("power_cost", POWER_COST),
        options.pop("render_mode", None),
        options.pop("render_size", RENDER_SIZE),
        options.pop("baseline_scene", None),
    )
    if options:
        raise TypeError(f"unknown options: {sorted(options)}")
    return task


class WormEnv(gymnasium.Env):
    """One worm on the scene's ground, its links driven by the agent.

    Args:
        scene: a :class:`vermis.Scene`, a scene file's path, or None for the
            book's seven-point worm on ideal spikes.
        action: "rates" (kinematic drive), "inputs" (dynamic drives) or
            "auto" (the one the scene's drive takes).
        reward: "speed" (the centre's forward speed over the step, m/s;
            Worm-v0), "speed_minus_power" (that speed minus ``power_cost``
            times the actuators' power Σ_j |μ_j l̇_j| over the step, W;
            Worm-v1) or "efficiency" (the speed over the actuators' net
            power, clipped below at ``power_floor``).
        frame_skip: physics steps per action (default: a quarter of the
            time a constructed gait's resting set takes to move on by one
            point).
        randomize: ``{path: (lo, hi)}``: scene fields (the sweep's path
            syntax, e.g. ``"worms[0].start"``) drawn uniformly at each reset
            from the environment's seeded generator.
        power_floor: W, the smallest power the efficiency divides by.
        power_cost: m/J, the power's weight in "speed_minus_power".
        render_mode: None or "rgb_array" (``render()`` returns the worm now
            as a (height, width, 3) uint8 image).
        render_size: (width, height) of a frame, pixels.
        baseline_scene: the scene whose own run :meth:`baseline_return`
            scores (default: ``scene``, driven by its own gait).

    Each step's info holds ``t`` (s), ``speed`` (m/s) and ``power`` (W), and
    ``error`` when a blow-up terminates the episode.
    """

    metadata = {"render_modes": list(RENDER_MODES)}

    def __init__(self, scene: Scene | str | os.PathLike | None = None, **options: Any):
        self._task = _task(scene, dict(options))
        self.metadata = self._task.metadata(type(self).metadata)
        self.render_mode = self._task.render_mode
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
        if options:
            raise ValueError(f"reset: unknown options {sorted(options)} (a WormEnv takes none)")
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
        reward, speed, power = task.outcome(moved, sim.take_work(), sim.take_energy())
        reward = 0.0 if terminated else float(reward[0])
        truncated = not terminated and not sim.running
        info.update(t=sim.t, speed=float(speed[0]), power=float(power[0]))
        return self._observation(), reward, terminated, truncated, info

    def gait_action(self) -> np.ndarray:
        """The action that reproduces the scene's own gait over the coming
        step: for a kinematic drive the mean rates of that gait over the
        step (from the links' lengths now, so that a worm that follows it
        from a reset moves as the scene's gait does, to the action's time
        resolution), normalised and clipped to ±1; for a dynamic drive
        zeros, since the scene's own input forces go on acting under the
        agent's."""
        task = self._task
        if task.kind == "inputs":
            return np.zeros(task.action_space.shape)
        sim = self.simulation
        # The run's last step may be shorter than the others.
        span = min(task.frame_skip, sim.total_steps - sim.steps) * task.dt
        if span <= 0:
            return np.zeros(task.action_space.shape)
        rates = sim.gait_rates(span)[0]
        return np.clip(rates / task.scale, -1.0, 1.0)

    def baseline_return(self) -> float:
        """The return of an episode in which the baseline scene drives
        itself (its own gait and controllers, no actions, no random
        fields), scored with this environment's steps and reward: what a
        policy has to beat. SimulationError if it blows up."""
        task = self._task
        sim = Simulation(task.baseline_scene)
        total = 0.0
        while sim.running:
            before = sim.positions[0].mean()
            sim.step(task.frame_skip)
            moved = np.array([sim.positions[0].mean() - before])
            total += float(task.outcome(moved, sim.take_work(), sim.take_energy())[0][0])
        return total

    def render(self):
        """The worm now as an RGB image (height, width, 3), uint8, under
        ``render_mode="rgb_array"``; None without a render mode."""
        if self.render_mode is None:
            return None
        return self.simulation.render(*self._task.render_size)

    def _observation(self) -> np.ndarray:
        sim = self.simulation
        return self._task.observe(sim.positions[0], sim.velocities[0], sim.modes[0])


def _masked(values: np.ndarray, mask: np.ndarray, key: str, into: dict[str, Any]) -> None:
    """``into[key]`` and its mask ``into["_" + key]``, as Gymnasium's vector
    envs give an info that some sub-environments have (zeros elsewhere)."""
    if mask.any():
        into[key] = np.where(mask, values, np.zeros_like(values))
        into["_" + key] = mask.copy()


class WormVectorEnv(VectorEnv):
    """``num_envs`` worms stepped in parallel in Rust (every core, without
    the GIL). Takes WormEnv's arguments; sub-environment i is seeded with
    ``seed + i``, so it runs as a WormEnv reset with that seed does.

    ``autoreset_mode`` (an :class:`~gymnasium.vector.AutoresetMode` or its
    value), as Gymnasium's ``SyncVectorEnv`` does it:

    - NEXT_STEP (default): the step after an episode's end resets that
      sub-environment (reward 0, not terminated, not truncated);
    - SAME_STEP: the ending step resets it at once and returns the new
      episode's first observation; the last one is in ``infos["final_obs"]``
      and its info in ``infos["final_info"]`` (masks ``_final_obs``,
      ``_final_info``);
    - DISABLED: nothing resets by itself; ``reset(options={"reset_mask":
      mask})`` resets the sub-environments where the bool mask is True, and
      stepping one that ended first raises ResetNeeded.

    Infos are dicts of arrays, each key with its ``_key`` mask.
    ``render()`` returns one frame per sub-environment.
    """

    metadata = {"render_modes": list(RENDER_MODES), "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int,
        scene: Scene | str | os.PathLike | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        **options: Any,
    ):
        if num_envs < 1:
            raise ValueError(f"num_envs: {num_envs} must be at least 1")
        try:
            self.autoreset_mode = AutoresetMode(autoreset_mode)
        except ValueError:
            modes = [m.value for m in AutoresetMode]
            raise ValueError(f"autoreset_mode: {autoreset_mode!r} is not one of {modes}") from None
        self._task = _task(scene, dict(options))
        self.metadata = {**self._task.metadata(type(self).metadata), "autoreset_mode": self.autoreset_mode}
        self.render_mode = self._task.render_mode
        self.num_envs = num_envs
        self.single_action_space = self._task.action_space
        self.single_observation_space = self._task.observation_space
        links = self.single_action_space.shape[0]
        self.action_space = spaces.Box(-1.0, 1.0, shape=(num_envs, links), dtype=np.float64)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(num_envs, 3 * self._task.points), dtype=np.float64)
        self._rngs = [np.random.default_rng() for _ in range(num_envs)]
        self._batch: Batch | None = None
        self._ended = np.zeros(num_envs, dtype=bool)

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed if isinstance(seed, int) else None)
        options = dict(options or {})
        mask = self._reset_mask(options.pop("reset_mask", None))
        if options:
            raise ValueError(f"reset: unknown options {sorted(options)} (only 'reset_mask')")
        seeds = self._seeds(seed)
        for e in np.flatnonzero(mask):
            if seeds[e] is not None:
                self._rngs[e] = gymnasium.utils.seeding.np_random(seeds[e])[0]
        if self._batch is None or mask.all():
            self._batch = Batch([self._task.sample_scene(rng) for rng in self._rngs])
        else:
            for e in np.flatnonzero(mask):
                self._batch.reset(int(e), self._task.sample_scene(self._rngs[e]))
        self._ended[mask] = False
        infos: dict[str, Any] = {}
        _masked(self._batch.t, mask, "t", infos)
        return self._observations(), infos

    def _seeds(self, seed) -> list[int | None]:
        if seed is None:
            return [None] * self.num_envs
        if isinstance(seed, int):
            return [seed + i for i in range(self.num_envs)]
        seeds = list(seed)
        if len(seeds) != self.num_envs:
            raise ValueError(f"reset: {len(seeds)} seeds for {self.num_envs} sub-environments")
        return seeds

    def _reset_mask(self, mask) -> np.ndarray:
        """The sub-environments a reset resets: all, or a reset_mask's."""
        if mask is None:
            return np.ones(self.num_envs, dtype=bool)
        if not isinstance(mask, np.ndarray) or mask.dtype != np.bool_ or mask.shape != (self.num_envs,):
            raise ValueError(f"reset: options['reset_mask'] must be a numpy bool array of shape ({self.num_envs},)")
        if not mask.any():
            raise ValueError("reset: options['reset_mask'] resets nothing (no True)")
        if self._batch is None and not mask.all():
            raise gymnasium.error.ResetNeeded("the first reset resets every sub-environment (no reset_mask)")
        return mask

    def step(self, actions):
        if self._batch is None:
            raise gymnasium.error.ResetNeeded("call reset() first")
        batch, task, mode = self._batch, self._task, self.autoreset_mode
        if mode == AutoresetMode.DISABLED and self._ended.any():
            ended = np.flatnonzero(self._ended).tolist()
            raise gymnasium.error.ResetNeeded(
                f"sub-environments {ended} ended: reset them with reset(options={{'reset_mask': mask}})"
            )
        restart = self._ended if mode == AutoresetMode.NEXT_STEP else np.zeros(self.num_envs, dtype=bool)
        for e in np.flatnonzero(restart):
            batch.reset(int(e), task.sample_scene(self._rngs[e]))
        actions = task.drive(actions)
        before = batch.positions.mean(axis=1)
        batch.step(actions, task.kind, task.frame_skip, skip=restart.tolist())
        moved = batch.positions.mean(axis=1) - before
        errors = batch.errors
        stepped = ~restart
        terminated = np.array([e is not None for e in errors]) & stepped
        rewards, speed, power = task.outcome(moved, batch.take_work(), batch.take_energy())
        rewards = np.where(terminated | restart, 0.0, rewards)
        truncated = ~terminated & ~batch.running & stepped
        ended = terminated | truncated
        infos = self._step_infos(stepped, terminated, errors, speed, power)
        if mode == AutoresetMode.SAME_STEP and ended.any():
            infos = self._reset_ended(ended, infos)
            self._ended[:] = False
        else:
            self._ended = ended
        return self._observations(), rewards, terminated, truncated, infos

    def _step_infos(self, stepped, terminated, errors, speed, power) -> dict[str, Any]:
        """WormEnv's infos of the stepped sub-environments (a restarted
        one has its reset's), batched."""
        infos: dict[str, Any] = {}
        _masked(self._batch.t, np.ones(self.num_envs, dtype=bool), "t", infos)
        _masked(speed, stepped, "speed", infos)
        _masked(power, stepped, "power", infos)
        if terminated.any():
            infos["error"] = np.array([e if k else None for e, k in zip(errors, terminated)], dtype=object)
            infos["_error"] = terminated.copy()
        return infos

    def _reset_ended(self, ended: np.ndarray, infos: dict[str, Any]) -> dict[str, Any]:
        """SAME_STEP: the ended episodes' last observations and infos go
        into final_obs and final_info, and they start again now."""
        final_obs = np.full(self.num_envs, None, dtype=object)
        last = self._observations()
        for e in np.flatnonzero(ended):
            final_obs[e] = last[e]
        final_info: dict[str, Any] = {}
        for key in [k for k in infos if not k.startswith("_")]:
            mask = infos["_" + key] & ended
            if mask.any():
                values = infos[key]
                final_info[key] = np.where(mask, values, None) if values.dtype == object else np.where(mask, values, 0)
                final_info["_" + key] = mask
        for e in np.flatnonzero(ended):
            self._batch.reset(int(e), self._task.sample_scene(self._rngs[e]))
        # The reset ones' infos are their resets': t only.
        running = ~ended
        out: dict[str, Any] = {}
        _masked(self._batch.t, np.ones(self.num_envs, dtype=bool), "t", out)
        for key in ("speed", "power", "error"):
            if key in infos:
                _masked(infos[key], infos["_" + key] & running, key, out)
        out["final_obs"], out["_final_obs"] = final_obs, ended.copy()
        out["final_info"], out["_final_info"] = final_info, ended.copy()
        return out

    def render(self) -> tuple[np.ndarray, ...] | None:
        """Every sub-environment's frame (WormEnv.render's), or None without
        a render mode."""
        if self.render_mode is None:
            return None
        if self._batch is None:
            raise gymnasium.error.ResetNeeded("call reset() first")
        size = self._task.render_size
        return tuple(self._batch.render(e, *size) for e in range(self.num_envs))

    def _observations(self) -> np.ndarray:
        batch = self._batch
        return self._task.observe(batch.positions, batch.velocities, batch.modes)


def hill_scenes() -> tuple[Scene, Scene]:
    """HILLY 1's climb of the stretched Example 2.36 hill (strong spikes,
    the book's data): without its controller, for an agent to drive, and
    with it (the gear-shifting controller choosing a per cycle by the
    book's (2.93)), the baseline."""
    controlled = Scene.from_str(HILL_CLIMB, "hill_climb.ron")
    control = "        control: Hilly(gear_shift: true),\n"
    if control not in HILL_CLIMB:
        raise RuntimeError("the hill climb's scene has lost its controller")
    return Scene.from_str(HILL_CLIMB.replace(control, ""), "hill_climb.ron"), controlled


def _hill_options(options: dict[str, Any]) -> dict[str, Any]:
    free, controlled = hill_scenes()
    if "scene" in options:
        raise TypeError("the hill climb has its own scene; use WormEnv(scene, ...) for another")
    defaults = {"reward": "speed_minus_power", "power_cost": HILL_POWER_COST, "baseline_scene": controlled}
    return {"scene": free, **defaults, **options}


def hill_env(**options: Any) -> WormEnv:
    """vermis/WormHill-v0: the hill climb as a WormEnv (WormEnv's options)."""
    return WormEnv(**_hill_options(options))


def hill_vector_env(num_envs: int, **options: Any) -> WormVectorEnv:
    """vermis/WormHill-v0's vector env: WormVectorEnv's options."""
    return WormVectorEnv(num_envs, **_hill_options(options))


gymnasium.register(
    id="vermis/WormHill-v0",
    entry_point="vermis.gym:hill_env",
    vector_entry_point="vermis.gym:hill_vector_env",
)
gymnasium.register(
    id="vermis/Worm-v0",
    entry_point="vermis.gym:WormEnv",
    vector_entry_point="vermis.gym:WormVectorEnv",
)
gymnasium.register(
    id="vermis/Worm-v1",
    entry_point="vermis.gym:WormEnv",
    vector_entry_point="vermis.gym:WormVectorEnv",
    kwargs={"reward": "speed_minus_power"},
)
