"""vermis.sweep and vermis.optimize from Python write what the command line
writes, shards and merges included, and return their tables."""

import subprocess

import pytest

import vermis
from conftest import ROOT

SCENE = ROOT / "scenes" / "gait_n7_a4.ron"
PARAMS = ["worms[0].gait.amplitude=0.05:0.3:3", "worms[0].load=10:30:2"]
WALL = "real_time_factor"


def without_wall(table):
    return {k: v for k, v in table.items() if k != WALL}


def test_a_sweep_from_python_in_shards_merges_to_the_command_lines(cli, tmp_path):
    for i in (1, 2):
        vermis.sweep(SCENE, PARAMS, tmp_path / f"s{i}", duration=2.0, shard=f"{i}/2")
    merged = vermis.sweep_merge(tmp_path / "merged", [tmp_path / "s1", tmp_path / "s2"])
    args = [a for p in PARAMS for a in ("--param", p)]
    subprocess.run([cli, "sweep", str(SCENE), *args, "--duration", "2", "--out", str(tmp_path / "cli")], check=True, capture_output=True)
    alone = vermis._table(tmp_path / "cli" / "sweep.csv")
    assert len(merged["run"]) == 6 and merged["run"] == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    assert without_wall(merged) == without_wall(alone)
    assert all(v > 0 for v in merged["sim_mean_speed"])


def test_an_optimisation_from_python_is_the_command_lines_byte_for_byte(cli, tmp_path):
    options = dict(model="theory", budget=12, restarts=2, seed=3, duration=2.0)
    table = vermis.optimize(SCENE, ["worms[0].gait.amplitude=0.05..0.3"], "speed", tmp_path / "py", **options)
    subprocess.run(
        [cli, "optimize", str(SCENE), "--param", "worms[0].gait.amplitude=0.05..0.3", "--objective", "speed",
         "--model", "theory", "--budget", "12", "--restarts", "2", "--seed", "3", "--duration", "2",
         "--out", str(tmp_path / "cli")],
        check=True, capture_output=True,
    )
    assert (tmp_path / "py" / "optimize.csv").read_bytes() == (tmp_path / "cli" / "optimize.csv").read_bytes()
    assert len(table["objective"]) == 12


def test_bad_arguments_raise_value_error_with_the_command_lines_message(tmp_path):
    with pytest.raises(ValueError, match="given twice"):
        vermis.sweep(SCENE, [PARAMS[0], PARAMS[0]], tmp_path / "twice")
    with pytest.raises(ValueError, match="shards missing: 2/2"):
        vermis.sweep(SCENE, PARAMS, tmp_path / "s1", duration=2.0, shard="1/2")
        vermis.sweep_merge(tmp_path / "merged", [tmp_path / "s1"])
