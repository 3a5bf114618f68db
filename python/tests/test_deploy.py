"""The Kubernetes Job the cluster page names: valid against Kubernetes' own
schema (strict: no unknown field), and holding what the page relies on."""

import subprocess

import kubernetes_validate
import yaml

from conftest import ROOT

JOB = ROOT / "deploy" / "k8s" / "sweep-job.yaml"


def test_the_sweep_job_validates_against_the_kubernetes_schema():
    job = yaml.safe_load(JOB.read_text())
    kubernetes_validate.validate(job, kubernetes_validate.latest_version(), strict=True)


def test_the_sweep_job_is_indexed_retries_shards_alone_and_runs_every_shard(cli, tmp_path):
    job = yaml.safe_load(JOB.read_text())
    spec = job["spec"]
    assert spec["completionMode"] == "Indexed"
    assert spec["backoffLimitPerIndex"] >= 1 and spec["maxFailedIndexes"] == spec["completions"]
    assert spec["template"]["spec"]["restartPolicy"] == "Never"
    container = spec["template"]["spec"]["containers"][0]
    env = {e["name"]: e["value"] for e in container["env"]}
    assert int(env["VERMIS_SHARDS"]) == spec["completions"] == spec["parallelism"]
    # The container's command, run as pod k would run it, makes shard k + 1
    # (with a shorter grid of the same shape).
    script = container["args"][0].replace("exec vermis", f"exec {cli}").replace("/data", str(tmp_path))
    env["VERMIS_SCENE"] = str(ROOT / env["VERMIS_SCENE"])
    env["VERMIS_ARGS"] = "--param worms[0].gait.amplitude=0.05:0.4:32 --duration 2"
    for k in (0, 15):
        run = {"JOB_COMPLETION_INDEX": str(k), **env}
        subprocess.run([*container["command"], script], env=run, check=True, capture_output=True)
        assert (tmp_path / "shards" / str(k + 1) / "sweep.csv").exists()
