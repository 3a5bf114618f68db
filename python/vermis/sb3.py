"""Stable-Baselines3's ``VecEnv`` over the Rust batch: SB3 takes its own
vector API, not Gymnasium's, so this adapter gives its algorithms
:class:`vermis.gym.WormVectorEnv`'s parallel worms.

    from stable_baselines3 import PPO
    from vermis.sb3 import WormVecEnv

    env = WormVecEnv(8, reward="speed_minus_power")     # vermis/Worm-v1's task
    PPO("MlpPolicy", env).learn(100_000)

SB3's conventions, as its ``DummyVecEnv`` keeps them: an episode's end
resets that worm in the same step (Gymnasium's SAME_STEP); ``dones`` is
terminated or truncated; the ended episode's last observation is
``infos[i]["terminal_observation"]`` and ``infos[i]["TimeLimit.truncated"]``
says it was cut off at the scene's duration rather than ended by a blow-up.
Needs stable-baselines3 (and so torch).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from .gym import WormVectorEnv

__all__ = ["WormVecEnv"]


class WormVecEnv(VecEnv):
    """``num_envs`` worms of one scene stepped in parallel in Rust, as an
    SB3 ``VecEnv``. Takes WormEnv's keyword arguments (``reward``,
    ``randomize``, ``render_mode``, …); sub-environment i is seeded with
    ``seed + i`` by :meth:`seed`, as SB3's own vector envs do."""

    def __init__(self, num_envs: int, scene=None, **options: Any):
        self.vector = WormVectorEnv(num_envs, scene, autoreset_mode=AutoresetMode.SAME_STEP, **options)
        self.render_mode = self.vector.render_mode
        super().__init__(num_envs, self.vector.single_observation_space, self.vector.single_action_space)
        self._actions: np.ndarray | None = None

    def reset(self) -> np.ndarray:
        seeds = self._seeds if any(s is not None for s in self._seeds) else None
        obs, infos = self.vector.reset(seed=seeds)
        self.reset_infos = _per_env(infos, self.num_envs)
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, -1)

    def step_wait(self):
        obs, rewards, terminated, truncated, infos = self.vector.step(self._actions)
        dones = terminated | truncated
        per_env = _per_env(infos, self.num_envs)
        for e in np.flatnonzero(dones):
            final = infos["final_info"]
            per_env[e] = {key: final[key][e] for key in final if not key.startswith("_") and final["_" + key][e]}
            per_env[e]["terminal_observation"] = infos["final_obs"][e]
            per_env[e]["TimeLimit.truncated"] = bool(truncated[e] and not terminated[e])
            self.reset_infos[e] = _per_env(infos, self.num_envs)[e]
        for e in np.flatnonzero(~dones):
            per_env[e]["TimeLimit.truncated"] = False
        return obs, rewards.astype(np.float32), dones, per_env

    def close(self) -> None:
        self.vector.close()

    def get_images(self):
        frames = self.vector.render()
        return list(frames) if frames is not None else [None] * self.num_envs

    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        """WormEnv's attributes that all the worms share (spaces, metadata,
        render_mode), once per index."""
        value = getattr(self.vector, attr_name) if attr_name != "metadata" else self.vector.metadata
        if attr_name in ("observation_space", "action_space"):
            value = getattr(self.vector, "single_" + attr_name)
        return [value for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        raise AttributeError(f"set_attr({attr_name!r}): the worms of a WormVecEnv share one task and take no attributes")

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list[Any]:
        raise AttributeError(
            f"env_method({method_name!r}): the worms of a WormVecEnv are one Rust batch, not WormEnvs to call"
        )

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]


def _per_env(infos: dict[str, Any], n: int) -> list[dict[str, Any]]:
    """Gymnasium's dict of masked arrays as SB3's list of dicts (the
    SAME_STEP final_* keys left out)."""
    out: list[dict[str, Any]] = [{} for _ in range(n)]
    for key, values in infos.items():
        if key.startswith("_") or key.startswith("final_"):
            continue
        mask = infos["_" + key]
        for e in np.flatnonzero(mask):
            out[e][key] = values[e]
    return out
