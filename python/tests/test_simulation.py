"""vermis.Simulation: numpy state in the documented shapes and frames, and
the forces and rates set from Python acting as they should."""

import numpy as np
import pytest

import vermis
from conftest import ROOT


def book(duration=2.0, dt=None):
    scene = vermis.Scene.load(ROOT / "scenes" / "gait_n7_a4.ron")
    scene.set("duration", duration)
    if dt is not None:
        scene.set("physics.dt", dt)
    return scene


def test_state_has_the_documented_shapes():
    sim = vermis.Simulation(book())
    assert sim.positions.shape == sim.velocities.shape == sim.ground_forces.shape == (1, 7)
    assert sim.modes.dtype == np.int8 and sim.modes.shape == (1, 7)
    assert sim.link_forces.shape == (1, 6) and sim.plane_positions.shape == (1, 7, 2)
    # On flat ground the position along it is the plane's x.
    assert np.allclose(sim.plane_positions[0, :, 0], sim.positions[0])
    # Head first, one rest length apart.
    assert np.allclose(-np.diff(sim.positions[0]), 1.0, atol=1e-6)


def test_stepping_follows_the_theory():
    sim = vermis.Simulation(book())
    assert sim.step(500) and sim.steps == 500 and sim.t == pytest.approx(0.5)
    assert not sim.step(10_000)
    assert sim.steps == sim.total_steps == 2000
    # The book's worm never skids: simulation and theory agree to the chain
    # solve's precision (measured 4.8e-10 in position, 8e-10 in speed).
    assert np.max(np.abs(sim.positions - sim.theory_positions)) < 1.5e-9
    assert np.all(sim.modes[0] >= 1)
    report = sim.report()
    assert report["worms"][0]["sim"]["mean_speed"] == pytest.approx(0.3, rel=2.5e-9)


def test_a_backward_push_is_held_by_the_spikes():
    """Ideal spikes take any backward force: a push of f on every point
    adds N f to the spikes' mean reaction and leaves the gait's speed."""
    pushed, free = vermis.Simulation(book()), vermis.Simulation(book())
    push = 2.5
    pushed.set_point_forces(np.full((1, 7), -push))
    total = {id(pushed): 0.0, id(free): 0.0}
    for _ in range(2000):
        for sim in (pushed, free):
            sim.step()
            total[id(sim)] += sim.ground_forces.sum()
    extra = (total[id(pushed)] - total[id(free)]) / 2000
    # Measured: 1e-14 relative, and the same positions bit for bit.
    assert extra == pytest.approx(7 * push, rel=1e-12)
    assert np.allclose(pushed.positions, free.positions, rtol=0, atol=1e-12)


def test_commanded_rates_move_the_links_and_stop_at_their_stroke():
    sim = vermis.Simulation(book(dt=1e-3))
    (low, high) = sim.link_strokes[0, 0]
    assert high - low == pytest.approx(0.1)
    rates = np.zeros((1, 6))
    rates[0, 0] = -0.05  # contract the head's link
    sim.set_link_rates(rates)
    sim.step(1000)
    head_link = sim.positions[0, 0] - sim.positions[0, 1]
    theory_link = sim.theory_positions[0, 0] - sim.theory_positions[0, 1]
    # 1 s at −0.05 m/s would take it to 0.95; its stroke ends at `low`.
    # The motors hold the commanded lengths exactly (measured to rounding).
    assert head_link == pytest.approx(max(1.0 - 0.05, low), abs=1e-12)
    assert theory_link == pytest.approx(head_link, abs=1e-12)
    others = -np.diff(sim.positions[0])[1:]
    assert np.allclose(others, 1.0, rtol=0, atol=1e-12)


def test_inputs_and_rates_are_refused_where_they_do_not_drive():
    kinematic = vermis.Simulation(book())
    with pytest.raises(ValueError, match="kinematic drive"):
        kinematic.set_link_inputs(np.zeros((1, 6)))
    with pytest.raises(ValueError, match=r"shape \[1, 6\]"):
        kinematic.set_link_rates(np.zeros((1, 5)))
    with pytest.raises(ValueError, match="not a finite number"):
        kinematic.set_point_forces(np.full((1, 7), np.nan))
    dynamic = vermis.Simulation(vermis.Scene.load(ROOT / "scenes" / "force_n3.ron"))
    with pytest.raises(ValueError, match="dynamic drive"):
        dynamic.set_link_rates(np.zeros((1, 2)))


def test_link_inputs_add_to_a_dynamic_drive():
    """An input u on a link adds to the drive's own force on it: the
    scene's prescribed force with its mean raised by u moves the worm as
    the plain scene does with u set from Python."""
    path = ROOT / "scenes" / "force_n3.ron"
    raised = vermis.Scene.load(path)
    raised.set("worms[0].drive.links[0].mean", 3.0)
    by_scene = vermis.Simulation(raised)
    by_python = vermis.Simulation(vermis.Scene.load(path))
    by_python.set_link_inputs(np.array([[3.0, 0.0]]))
    by_scene.step(2000)
    by_python.step(2000)
    # Measured: the same positions bit for bit.
    assert np.allclose(by_python.positions, by_scene.positions, rtol=0, atol=1e-12)
    # And the input did move it: 2 s of a 3 N tension on unit masses.
    plain = vermis.Simulation(vermis.Scene.load(path))
    plain.step(2000)
    assert np.max(np.abs(by_python.positions - plain.positions)) > 0.1


def test_actuator_work_is_the_reports_power():
    """take_work integrates −Σ μ_j l̇_j step by step; the report tallies the
    power balance over whole periods after the first. In the periodic
    steady state both give the same mean actuator power."""
    sim = vermis.Simulation(book(duration=5.0))
    sim.step(1000)
    sim.take_work()  # the first period: the report leaves it out too
    sim.step(4000)
    mean_power = sim.take_work()[0] / 4.0
    reported = sim.report()["worms"][0]["sim"]["power"]["actuator"]
    assert mean_power == pytest.approx(reported, rel=1e-9)
    assert mean_power > 0


def test_set_brake_is_the_scenes_brake():
    # finite_spikes_n3_a1.ron braked with F+ = 1.5: the resting spike gives
    # way and the worm walks backwards, the same run as the scene's
    # `control: Brake(friction: 1.5)`, simulation and theory.
    path = ROOT / "scenes" / "finite_spikes_n3_a1.ron"
    text = path.read_text().replace("load: 8.8827,", "load: 8.8827, control: Brake(friction: 1.5),")
    by_scene = vermis.run(vermis.Scene.from_str(text))["worms"][0]
    sim = vermis.Simulation(vermis.Scene.load(path))
    sim.set_brake(1.5)
    while sim.step(1000):
        pass
    by_call = sim.report()["worms"][0]
    assert by_call["sim"]["mean_speed"] == by_scene["sim"]["mean_speed"] < -0.14
    assert by_call["theory"]["mean_speed"] == by_scene["theory"]["mean_speed"]
    for bad in (-1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="finite force"):
            sim.set_brake(bad)
