"""Runs a shipped scene and plots every point's x_i(t) against the theory.

    python python/examples/against_theory.py [SCENE] [--out FILE.png]

Needs matplotlib (pip install matplotlib).
"""

import argparse
import pathlib

import numpy as np

import vermis

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene", nargs="?", default=str(ROOT / "scenes" / "gait_n7_a4.ron"))
    parser.add_argument("--out", default="against_theory.png")
    args = parser.parse_args()

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    report = vermis.run(vermis.Scene.load(args.scene))
    t = report["trajectory"]["t"]
    fig, ax = plt.subplots(figsize=(8, 5))
    for name, worm in report["trajectory"]["worms"].items():
        for i in range(worm["x"].shape[1]):
            label = f"{name}: simulation" if i == 0 else None
            ax.plot(t, worm["x"][:, i], color="tab:blue", lw=1.2, label=label)
            label = f"{name}: theory" if i == 0 else None
            ax.plot(t, worm["theory_x"][:, i], color="black", lw=0.8, ls="--", label=label)
        error = np.max(np.abs(worm["x"] - worm["theory_x"]))
        print(f"{name}: largest |x_i - theory| = {error:.3g} m")
    for worm in report["worms"]:
        print(
            f"{worm['name']}: mean speed {worm['sim']['mean_speed']:.6f} m/s, "
            f"theory {worm['theory']['mean_speed']:.6f} m/s"
        )
    ax.set_xlabel("t [s]")
    ax.set_ylabel("x_i [m]")
    ax.set_title(report["scene"])
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
