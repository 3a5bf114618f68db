"""Worm-like locomotion robots on rapier, checked against the analytic theory.

- :class:`Scene` — a validated scene file (``Scene.load``, ``Scene.from_str``,
  ``scene.set(path, value)``); invalid scenes raise :class:`SceneError`.
- :func:`run` — a whole run: report.json's content as a dict, and the
  trajectory as numpy arrays.
- :class:`Simulation` — a run stepped from Python, its state as numpy arrays.
- :func:`sweep`, :func:`optimize` and their merges — the command line's
  sweeps and optimisations (shards included), returning their tables.
- :mod:`vermis.gym` — Gymnasium environments (``WormEnv``,
  ``WormVectorEnv``, registered as ``vermis/Worm-v1``, the default task,
  ``vermis/Worm-v0`` and ``vermis/WormHill-v0``); needs ``gymnasium``.
"""

import csv as _csv

from . import _vermis
from ._vermis import (
    BOOK_WORM,
    HILL_CLIMB,
    Batch,
    Scene,
    SceneError,
    Simulation,
    SimulationError,
    run,
)

__all__ = [
    "BOOK_WORM",
    "HILL_CLIMB",
    "Batch",
    "Scene",
    "SceneError",
    "Simulation",
    "SimulationError",
    "run",
    "sweep",
    "sweep_merge",
    "optimize",
    "optimize_merge",
]


def _table(path):
    """A CSV the command wrote as {column: list}, numbers as floats (an
    empty field, an error row's, as None)."""

    def value(text):
        if text == "":
            return None
        try:
            return float(text)
        except ValueError:
            return text

    with open(path, newline="") as f:
        rows = list(_csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: [value(row[k]) for row in body] for k, name in enumerate(header)}


def sweep(scene, param, out, *, duration=None, shard=None):
    """``vermis sweep SCENE --param P... --out OUT [--duration T] [--shard I/N]``:
    writes sweep.csv and sweep.json into ``out`` (and sweep.png for a whole
    sweep), and returns sweep.csv as ``{column: list}``."""
    return _table(_vermis.sweep(str(scene), list(param), str(out), duration, shard))


def sweep_merge(out, shards):
    """``vermis sweep-merge --out OUT SHARD_DIR...``: the shards checked and
    merged in grid order; returns the merged sweep.csv as ``{column: list}``."""
    return _table(_vermis.sweep_merge(str(out), [str(s) for s in shards]))


def optimize(scene, param, objective, out, **options):
    """``vermis optimize SCENE --param P... --objective O --out OUT`` with the
    command line's other options as keywords (``budget``, ``seed``,
    ``restarts``, ``shard``, ``model``, ``require``, ``over``, ``worst``,
    ``minimize``, ``population``, ``verify``, ``duration``); returns
    optimize.csv, every evaluation, as ``{column: list}``."""
    return _table(_vermis.optimize(str(scene), list(param), objective, str(out), **options))


def optimize_merge(out, shards):
    """``vermis optimize-merge --out OUT SHARD_DIR...``; returns the merged
    optimize.csv as ``{column: list}``."""
    return _table(_vermis.optimize_merge(str(out), [str(s) for s in shards]))
