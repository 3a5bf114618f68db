"""Stepping releases the GIL: while one thread is inside a long step(),
another keeps stepping its own simulation."""

import threading
import time

import vermis
from conftest import ROOT


def scene(duration):
    s = vermis.Scene.load(ROOT / "scenes" / "gait_n7_a4.ron")
    s.set("duration", duration)
    return s


def test_two_threads_step_two_simulations_concurrently():
    long_run, short_runs = vermis.Simulation(scene(20.0)), vermis.Simulation(scene(60.0))
    span = {}

    def step_long():
        span["start"] = time.perf_counter()
        long_run.step(20_000)
        span["end"] = time.perf_counter()

    worker = threading.Thread(target=step_long)
    worker.start()
    calls = []
    while worker.is_alive():
        started = time.perf_counter()
        short_runs.step(20)
        calls.append((started, time.perf_counter()))
    worker.join()
    inside = [(a, b) for a, b in calls if a > span["start"] and b < span["end"]]
    overlap = sum(b - a for a, b in inside)
    # Holding the GIL, the long step would leave this thread at most one
    # switch interval (5 ms) of its ~1 s; released, it steps all along.
    assert overlap > 0.5 * (span["end"] - span["start"])
    assert long_run.steps == 20_000
