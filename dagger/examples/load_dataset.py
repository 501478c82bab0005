#!/usr/bin/python3
"""Loads a `swarmsim train` dataset folder with plain h5py and prints what it holds.

usage: /usr/bin/python3 dagger/examples/load_dataset.py OUT_DIR   (or one iter_<k>.h5 file)
"""
import glob
import os
import re
import sys

import h5py
import numpy as np


def iteration_files(path):
    if os.path.isfile(path):
        return [path]
    files = glob.glob(os.path.join(path, "data", "iter_*.h5"))
    return sorted(files, key=lambda f: int(re.search(r"iter_(\d+)\.h5$", f).group(1)))


def demo_key(name):
    _, episode, agent = name.split("_")
    return int(episode), int(agent)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    demos = steps = 0
    for f in iteration_files(sys.argv[1]):
        with h5py.File(f, "r") as h5:
            data = h5["data"]
            names = sorted(data.keys(), key=demo_key)
            print(f"{f}: iteration {data.attrs['iteration']}, seed {data.attrs['seed']}, "
                  f"{len(names)} demos, {data.attrs['total']} agent-steps")
            first = data[names[0]]
            for key in ("obs/detections", "obs/detection_count", "obs/depth", "obs/imu",
                        "actions", "executed_expert"):
                print(f"  {names[0]}/{key} {first[key].shape} {first[key].dtype}")
            expert = np.concatenate([data[n]["executed_expert"][()] for n in names])
            actions = np.concatenate([data[n]["actions"][()] for n in names])
            print(f"  expert executed {expert.mean():.3f}, mean |a_exp| "
                  f"{np.linalg.norm(actions, axis=1).mean():.3f} m/s")
            demos += len(names)
            steps += int(data.attrs["total"])
    print(f"total: {demos} demos, {steps} agent-steps")


if __name__ == "__main__":
    main()
