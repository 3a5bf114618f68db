"""A video of the book's constructed gait on the default task, recorded
by Gymnasium's RecordVideo wrapper from the environment's rgb_array frames
(the same pictures as `vermis run --animate`).

    python python/examples/record_video.py [--out videos] [--seconds 4]

RecordVideo writes MP4 through moviepy (`pip install moviepy`); prints
the file written and the episode's return.
"""

import argparse
import pathlib

import gymnasium
import vermis
import vermis.gym  # registers vermis/Worm-v1
from gymnasium.wrappers import RecordVideo


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("videos"))
    parser.add_argument("--seconds", type=float, default=4.0, help="the episode's length (≥ 2: two gait periods)")
    args = parser.parse_args()
    scene = vermis.Scene.from_str(vermis.BOOK_WORM, "book_worm.ron")
    scene.set("duration", args.seconds)
    env = gymnasium.make("vermis/Worm-v1", scene=scene, render_mode="rgb_array")
    env = RecordVideo(env, str(args.out), episode_trigger=lambda episode: True, name_prefix="book-gait")
    env.reset(seed=0)
    total, done = 0.0, False
    while not done:
        _, reward, terminated, truncated, _ = env.step(env.unwrapped.gait_action())
        total += reward
        done = terminated or truncated
    env.close()
    for video in sorted(args.out.glob("book-gait*.mp4")):
        print(f"wrote {video} ({video.stat().st_size} bytes)")
    print(f"the book's gait earned {total:.2f} over {args.seconds:g} s")


if __name__ == "__main__":
    main()
