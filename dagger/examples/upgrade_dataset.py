#!/usr/bin/python3
"""Rewrites DAgger datasets written before issue 30 (HDF5 superblock 0, no metadata checksums, the
config as a variable-length string in the unchecksummed global heap) in the format swarmsim now
writes and reads: HDF5 1.8, the config a fixed-length string; the content is copied unchanged.

usage: /usr/bin/python3 dagger/examples/upgrade_dataset.py RUN/data/iter_0.h5 [more files...]
"""
import os
import sys

import h5py
import numpy as np


def upgrade(path):
    tmp = path + ".tmp"
    with h5py.File(path, "r") as src, h5py.File(tmp, "w", libver=("v108", "v108")) as dst:
        for name in src:
            src.copy(name, dst)
        for key, value in src.attrs.items():
            dst.attrs[key] = value
        config = dst["data"].attrs["config"]
        if isinstance(config, str):
            del dst["data"].attrs["config"]
            dst["data"].attrs["config"] = np.bytes_(config.encode("utf-8"))
    with open(tmp, "rb") as f:
        os.fsync(f.fileno())
    os.replace(tmp, path)


if __name__ == "__main__":
    for p in sys.argv[1:]:
        upgrade(p)
        print(f"upgraded {p}")
