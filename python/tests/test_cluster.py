"""The shipped cluster recipes (deploy/slurm) on a real single-node Slurm.

CI starts one with `.ci/slurm-cluster start` and sets SLURM_CONF; these
tests submit the shipped scripts with sbatch, as a user does, and check
that the merged results equal the unsharded run, that a cancelled task is
named by the merge, and that resubmitting it alone restores the clean
result. Without a Slurm they are skipped, except in CI, where they fail.
"""

import csv
import os
import re
import shutil
import subprocess
import sys
import time

import pytest

from conftest import ROOT

DEPLOY = ROOT / "deploy" / "slurm"
SCENE = str(ROOT / "scenes" / "gait_n7_a4.ron")
SWEEP_ARGS = "--param worms[0].gait.amplitude=0.05:0.3:4 --param worms[0].load=10:30:2 --duration 3"
OPTIMIZE_ARGS = (
    "--param worms[0].gait.amplitude=0.05..0.3 --objective speed --model theory "
    "--restarts 3 --budget 24 --duration 3 --seed 7"
)
SHARDS = 3

HAVE_SLURM = shutil.which("sbatch") is not None and "SLURM_CONF" in os.environ
pytestmark = pytest.mark.skipif(
    not HAVE_SLURM and os.environ.get("CI") != "true",
    reason="no Slurm here (SLURM_CONF unset): .ci/slurm-cluster start brings one up",
)

# The states in which a job has ended.
ENDED = {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY", "BOOT_FAIL", "DEADLINE"}


def environment(cli, kind, args, out):
    """The variables the shipped scripts read, for `kind` into `out`."""
    return dict(
        os.environ,
        VERMIS=cli,
        VERMIS_KIND=kind,
        VERMIS_SCENE=SCENE,
        VERMIS_ARGS=args,
        VERMIS_SHARDS=str(SHARDS),
        VERMIS_OUT=str(out),
    )


def sbatch(env, script, *options, cwd):
    """Submits the shipped `script`; its job id."""
    done = subprocess.run(
        ["sbatch", "--parsable", *options, str(DEPLOY / script)],
        env=env, cwd=cwd, capture_output=True, text=True, check=True,
    )
    return done.stdout.strip().split(";")[0]


def states(job):
    """JobState of every task of `job` (an array has one per task)."""
    shown = subprocess.run(["scontrol", "show", "job", "-o", job], capture_output=True, text=True, check=True)
    return re.findall(r"JobState=(\S+)", shown.stdout)


def wait(job, seconds=120):
    """Waits until every task of `job` has ended; their states."""
    start = time.monotonic()
    while True:
        found = states(job)
        if found and all(s in ENDED for s in found):
            return found
        assert time.monotonic() - start < seconds, f"job {job} still {found} after {seconds} s"
        time.sleep(0.2)


def rows(path, drop=()):
    """A CSV's rows as dicts, without the columns `drop`."""
    with open(path, newline="") as f:
        return [{k: v for k, v in row.items() if k not in drop} for row in csv.DictReader(f)]


def unsharded(cli, kind, args, out):
    """The same run on one machine, without a scheduler."""
    subprocess.run([cli, kind, SCENE, *args.split(), "--out", str(out)], check=True, capture_output=True)
    return out


def submit_with_merge(cli, kind, args, out, cwd):
    """deploy/slurm/submit.sh as a user runs it; the merge job's state."""
    done = subprocess.run(
        [str(DEPLOY / "submit.sh")], env=environment(cli, kind, args, out), cwd=cwd,
        capture_output=True, text=True, check=True,
    )
    array, merge = done.stdout.split()[1], done.stdout.split()[2]
    assert all(s == "COMPLETED" for s in wait(array)), states(array)
    return wait(merge)


def test_a_sweep_array_merges_to_the_unsharded_run(cli, tmp_path):
    started = time.monotonic()
    state = submit_with_merge(cli, "sweep", SWEEP_ARGS, tmp_path / "cluster", tmp_path)
    print(f"sweep of {SHARDS} shards on Slurm: {time.monotonic() - started:.1f} s")
    assert state == ["COMPLETED"], [p.read_text() for p in tmp_path.glob("vermis-merge-*.log")]
    merged = tmp_path / "cluster" / "merged" / "sweep.csv"
    alone = unsharded(cli, "sweep", SWEEP_ARGS, tmp_path / "alone") / "sweep.csv"
    wall = ("real_time_factor",)
    assert len(rows(merged)) == 8
    assert rows(merged, wall) == rows(alone, wall)


def test_optimisation_restarts_merge_byte_for_byte(cli, tmp_path):
    state = submit_with_merge(cli, "optimize", OPTIMIZE_ARGS, tmp_path / "cluster", tmp_path)
    assert state == ["COMPLETED"]
    merged = (tmp_path / "cluster" / "merged" / "optimize.csv").read_bytes()
    alone = (unsharded(cli, "optimize", OPTIMIZE_ARGS, tmp_path / "alone") / "optimize.csv").read_bytes()
    assert merged == alone


def test_a_cancelled_task_is_named_and_its_resubmission_restores_the_run(cli, tmp_path):
    out = tmp_path / "cluster"
    env = environment(cli, "sweep", SWEEP_ARGS, out)
    array = sbatch(env, "sweep.sbatch", f"--array=1-{SHARDS}", "--hold", cwd=tmp_path)
    subprocess.run(["scancel", f"{array}_2"], check=True)
    subprocess.run(["scontrol", "release", array], check=True)
    # Slurm may forget a task cancelled while pending; the others completed.
    assert sorted(wait(array)) in (["COMPLETED"] * (SHARDS - 1), ["CANCELLED"] + ["COMPLETED"] * (SHARDS - 1))
    assert not (out / "shards" / "2").exists()
    merge = sbatch(env, "merge.sbatch", f"--dependency=afterany:{array}", cwd=tmp_path)
    assert wait(merge) == ["FAILED"]
    log = (tmp_path / f"vermis-merge-{merge}.log").read_text()
    assert f"shards missing: 2/{SHARDS}" in log, log
    again = sbatch(env, "sweep.sbatch", "--array=2", cwd=tmp_path)
    assert wait(again) == ["COMPLETED"]
    assert wait(sbatch(env, "merge.sbatch", cwd=tmp_path)) == ["COMPLETED"]
    alone = unsharded(cli, "sweep", SWEEP_ARGS, tmp_path / "alone") / "sweep.csv"
    wall = ("real_time_factor",)
    assert rows(out / "merged" / "sweep.csv", wall) == rows(alone, wall)


def test_python_fans_a_sweep_out_through_submitit_on_slurm(cli, tmp_path):
    example = ROOT / "python" / "examples" / "cluster_sweep.py"
    done = subprocess.run(
        [sys.executable, str(example), "--shards", str(SHARDS), "--out", str(tmp_path / "py")],
        capture_output=True, text=True, check=True,
    )
    # submitit warns on stdout that this cluster keeps no accounting (sacct).
    last = done.stdout.strip().splitlines()[-1]
    assert last.startswith(f"slurm: {SHARDS} shards, 8 grid points"), done.stdout + done.stderr
    alone = unsharded(cli, "sweep", SWEEP_ARGS, tmp_path / "alone") / "sweep.csv"
    wall = ("real_time_factor",)
    assert rows(tmp_path / "py" / "merged" / "sweep.csv", wall) == rows(alone, wall)
