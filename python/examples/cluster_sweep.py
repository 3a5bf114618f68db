"""A sweep fanned out over a cluster from Python: each shard is one task of
a Slurm job array submitted by submitit (which runs the tasks as local
processes when there is no Slurm), then the shards are merged.

    python3 python/examples/cluster_sweep.py --shards 4 --out runs/amplitude

The merged table is the one `vermis sweep` gives on one machine.
"""

import argparse
import pathlib

import submitit

import vermis

ROOT = pathlib.Path(__file__).resolve().parents[2]


def shard(scene, params, duration, index, count, out):
    """One task: shard index/count of the sweep, into out/shards/index."""
    vermis.sweep(scene, params, out / "shards" / str(index), duration=duration, shard=f"{index}/{count}")
    return index


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", default=str(ROOT / "scenes" / "gait_n7_a4.ron"))
    parser.add_argument("--param", action="append", default=None)
    parser.add_argument("--duration", type=float, default=3.0)
    parser.add_argument("--shards", type=int, default=4)
    parser.add_argument("--out", type=pathlib.Path, required=True)
    args = parser.parse_args()
    params = args.param or ["worms[0].gait.amplitude=0.05:0.3:4", "worms[0].load=10:30:2"]
    executor = submitit.AutoExecutor(folder=args.out / "logs")
    executor.update_parameters(timeout_min=30, slurm_array_parallelism=args.shards)
    indices = range(1, args.shards + 1)
    jobs = executor.map_array(
        shard, *zip(*[(args.scene, params, args.duration, i, args.shards, args.out) for i in indices])
    )
    done = [job.result() for job in jobs]  # raises if a task failed
    table = vermis.sweep_merge(args.out / "merged", [args.out / "shards" / str(i) for i in done])
    speeds = table["sim_mean_speed"]
    print(f"{executor.cluster}: {len(done)} shards, {len(speeds)} grid points, fastest {max(speeds):.6f}")


if __name__ == "__main__":
    main()
