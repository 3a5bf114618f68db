"""Worm-like locomotion robots on rapier, checked against the analytic theory.

- :class:`Scene` — a validated scene file (``Scene.load``, ``Scene.from_str``,
  ``scene.set(path, value)``); invalid scenes raise :class:`SceneError`.
- :func:`run` — a whole run: report.json's content as a dict, and the
  trajectory as numpy arrays.
- :class:`Simulation` — a run stepped from Python, its state as numpy arrays.
- :mod:`vermis.gym` — Gymnasium environments (``WormEnv``,
  ``WormVectorEnv``, registered as ``vermis/Worm-v0``); needs ``gymnasium``.
"""

from ._vermis import (
    BOOK_WORM,
    Batch,
    Scene,
    SceneError,
    Simulation,
    SimulationError,
    run,
)

__all__ = [
    "BOOK_WORM",
    "Batch",
    "Scene",
    "SceneError",
    "Simulation",
    "SimulationError",
    "run",
]
