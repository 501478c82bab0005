#!/usr/bin/python3
"""Crash safety (issue 30): SIGKILL `swarmsim eval`, `sweep`, `train` and `collect` at random
points, rerun or resume them, and check that

  * after every kill, each file a later run or `collect` reads is absent or whole and equal to an
    uninterrupted run's (metrics.json and digest.txt digests, cell folders, datasets, weight files,
    checkpoint.yaml, results.csv / results.md),
  * every run that finishes, and the final rerun, gives the uninterrupted run's digests,
  * with a full disk (`ulimit -f`, RLIMIT_FSIZE) each command fails with a clear error and a
    non-zero exit, leaves nothing half-written (not even a temporary file) and damages nothing
    written before; the rerun without the limit gives the same digests.

usage: kill_test.py SWARMSIM SOURCE_DIR WORK_DIR [--kills N] [--commands eval,sweep,train,collect]
                    [--seed S] [--no-disk]
ctest runs it with 20 kills per command (a few minutes); the longer campaign is
  kill_test.py build/experiments/swarmsim . /tmp/kill --kills 200
"""
import argparse
import hashlib
import json
import random
import resource
import shutil
import subprocess
import sys
import time
from pathlib import Path

import h5py
import yaml


def sha(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


class Failure(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failure(what)


class Command:
    """One swarmsim command, its uninterrupted reference and the checks of a folder it wrote."""

    name = ""

    def __init__(self, exe, src, work):
        self.exe, self.src, self.work = exe, Path(src), Path(work) / self.name
        shutil.rmtree(self.work, ignore_errors=True)
        self.work.mkdir(parents=True)
        self.ref = self.work / "ref"
        self.out = self.work / "out"

    def argv(self, out):
        raise NotImplementedError

    def run(self, out, limit=None):
        def set_limit():
            if limit is not None:
                resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
        return subprocess.run(self.argv(out), capture_output=True, text=True, preexec_fn=set_limit)

    def start(self, out):
        return subprocess.Popen(self.argv(out), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def make_reference(self):
        t0 = time.monotonic()
        r = self.run(self.ref)
        self.seconds = time.monotonic() - t0
        check(r.returncode == 0, f"{self.name}: reference run failed: {r.stderr}")
        self.expected = self.state(self.ref)

    def state(self, out):
        """The digests of a finished folder."""
        raise NotImplementedError

    def check_partial(self, out):
        """Whatever a killed run left must be absent or equal to the reference."""
        raise NotImplementedError

    def fresh(self):
        shutil.rmtree(self.out, ignore_errors=True)


def metrics_digests(folder):
    """metrics.json's episode digests and digest.txt; None when the folder is not finished."""
    m = folder / "metrics.json"
    if not m.exists():
        return None
    doc = json.loads(m.read_text())  # a half-written file would not parse
    check((folder / "digest.txt").exists(), f"{folder}: metrics.json without digest.txt")
    return [e["digest"] for e in doc["episodes"]], (folder / "digest.txt").read_text()


class Eval(Command):
    name = "eval"

    def argv(self, out):
        return [self.exe, "eval", str(self.src / "tests/experiments/tiny.yaml"), "--episodes", "4",
                "--threads", "2", "--out", str(out)]

    def state(self, out):
        return metrics_digests(out)

    def check_partial(self, out):
        got = metrics_digests(out) if out.exists() else None
        check(got is None or got == self.expected, f"eval: {out} holds other digests than the reference")


class Sweep(Command):
    name = "sweep"

    def argv(self, out):
        return [self.exe, "sweep", str(self.src / "tests/experiments/tiny_sweep.yaml"), "--threads", "2",
                "--out", str(out)]

    def cells(self, out):
        return {p.parent.name: metrics_digests(p.parent) for p in sorted(out.glob("*/config.yaml"))}

    def state(self, out):
        return self.cells(out)

    def check_partial(self, out):
        if not out.exists():
            return
        for cell, got in self.cells(out).items():
            check(got is None or got == self.expected[cell], f"sweep: cell {cell} holds other digests")
        # What collect reads of the interrupted sweep: only finished cells, with their digests.
        check_out = self.work / "collect_check"
        shutil.rmtree(check_out, ignore_errors=True)
        r = subprocess.run([self.exe, "collect", str(out), "--out", str(check_out)], capture_output=True,
                           text=True)
        check(r.returncode in (0, 2), f"sweep: collect of a killed sweep exited {r.returncode}: {r.stderr}")
        if r.returncode == 0:
            lines = (check_out / "results.csv").read_text().splitlines()[1:]
            finished = {c for c, got in self.cells(out).items() if got}
            check({line.split(",")[0] for line in lines} <= finished, "sweep: collect read an unfinished cell")


class Train(Command):
    name = "train"

    def argv(self, out):
        return [self.exe, "train", str(self.src / "tests/experiments/tiny_dagger.yaml"), "--threads", "2",
                "--resume", "--out", str(out)]

    def files(self, out):
        """Every file a resume reads, by its digest: datasets (their checksum), weights, checkpoint."""
        got = {}
        for h5 in sorted(out.glob("data/iter_*.h5")):
            with h5py.File(h5, "r") as f:  # a partial file would not open
                got[h5.name] = int(f["data"].attrs["checksum"])
        for w in sorted(out.glob("checkpoints/*.weights")) + sorted(out.glob("student.weights")):
            got[w.name] = sha(w)
        ck = out / "checkpoint.yaml"
        if ck.exists():
            c = yaml.safe_load(ck.read_text())
            check(isinstance(c, dict) and {"rounds_done", "weights", "weights_digest"} <= set(c),
                  f"train: {ck} is incomplete")
            if c["weights"]:
                check((out / c["weights"]).exists(), f"train: {ck} names a missing weights file")
            got["checkpoint.yaml"] = c["rounds_done"]
        return got

    def state(self, out):
        return self.files(out)

    def check_partial(self, out):
        if not out.exists():
            return
        for name, value in self.files(out).items():
            if name == "checkpoint.yaml":
                check(value <= self.expected[name], "train: checkpoint past the reference")
            else:
                check(value == self.expected[name], f"train: {name} differs from the reference")


class Refit(Command):
    """`train --refit` on the finished reference run of `train`: reads its datasets, writes a student."""

    name = "refit"

    def __init__(self, train):
        super().__init__(train.exe, train.src, train.work.parent)
        self.data = train.ref
        r = self.run(self.ref)
        check(r.returncode == 0, f"refit: reference run failed: {r.stderr}")
        self.expected = self.state(self.ref)

    def argv(self, out):
        return [self.exe, "train", str(self.src / "tests/experiments/tiny_dagger.yaml"), "--threads", "2",
                "--refit", str(self.data), "--out", str(out)]

    def state(self, out):
        w = out / "student.weights"
        return sha(w) if w.exists() else None

    def check_partial(self, out):
        check(self.state(out) in (None, self.expected), "refit: student.weights differs from the reference")


class Collect(Command):
    name = "collect"

    def __init__(self, exe, src, work, sweep_dir):
        super().__init__(exe, src, work)
        self.input = self.work / "input"
        shutil.copytree(sweep_dir, self.input, ignore=shutil.ignore_patterns("results.*"))

    def argv(self, out):
        return [self.exe, "collect", str(self.input), "--out", str(out)]

    def state(self, out):
        return {f: sha(out / f) for f in ("results.csv", "results.md")}

    def check_partial(self, out):
        for f in ("results.csv", "results.md"):
            p = out / f
            check(not p.exists() or sha(p) == self.expected[f], f"collect: {p} is not the reference's")


def leftovers(folder):
    return sorted(str(p) for p in Path(folder).rglob("*.tmp")) if Path(folder).exists() else []


def kill_campaign(cmd, kills, rng, log):
    """SIGKILL at `kills` random points that hit a live process; returns (kills, runs finished)."""
    cmd.fresh()
    hit = finished = 0
    while hit < kills:
        p = cmd.start(cmd.out)
        try:
            rc = p.wait(timeout=rng.uniform(0.0, 1.2 * cmd.seconds))
            check(rc == 0, f"{cmd.name}: a rerun exited {rc}")
            check(cmd.state(cmd.out) == cmd.expected, f"{cmd.name}: a finished rerun differs from the reference")
            finished += 1
            cmd.fresh()  # start over, so that the next kills fall into a run again
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
            hit += 1
            cmd.check_partial(cmd.out)
    r = cmd.run(cmd.out)
    check(r.returncode == 0, f"{cmd.name}: the final rerun failed: {r.stderr}")
    check(cmd.state(cmd.out) == cmd.expected, f"{cmd.name}: the final rerun differs from the reference")
    log(f"{cmd.name}: {hit} kills survived, {finished + 1} reruns finished with the reference digests "
        f"(reference run {cmd.seconds:.2f} s)")
    return hit, finished


def disk_full(cmd, limit, log, keep_previous=False):
    """The command under a file-size limit: a clear error, nothing half-written, nothing damaged."""
    if not keep_previous:
        cmd.fresh()
    before = cmd.state(cmd.out) if keep_previous else None
    r = cmd.run(cmd.out, limit=limit)
    check(r.returncode != 0, f"{cmd.name}: succeeded past a {limit}-byte file-size limit")
    check("File too large" in r.stderr, f"{cmd.name}: no clear error under ulimit -f: {r.stderr!r}")
    check(r.returncode not in (-25, 153), f"{cmd.name}: killed by SIGXFSZ")
    check(not leftovers(cmd.out), f"{cmd.name}: temporary files left behind: {leftovers(cmd.out)}")
    cmd.check_partial(cmd.out)
    if keep_previous:
        check(cmd.state(cmd.out) == before, f"{cmd.name}: a failed rerun damaged the earlier results")
    message = r.stderr.strip().splitlines()[-1]
    r = cmd.run(cmd.out)
    check(r.returncode == 0 and cmd.state(cmd.out) == cmd.expected,
          f"{cmd.name}: the rerun after the full disk differs: {r.stderr}")
    log(f"{cmd.name}: file-size limit {limit} B: exit 1, '{message}', nothing partial; rerun equal")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("swarmsim")
    ap.add_argument("source_dir")
    ap.add_argument("work_dir")
    ap.add_argument("--kills", type=int, default=20)
    ap.add_argument("--commands", default="eval,sweep,train,collect")
    ap.add_argument("--seed", type=int, default=30)
    ap.add_argument("--no-disk", action="store_true")
    a = ap.parse_args()
    rng = random.Random(a.seed)

    def log(line):
        print(line, flush=True)

    wanted = a.commands.split(",")
    try:
        sweep = Sweep(a.swarmsim, a.source_dir, a.work_dir)
        sweep.make_reference()
        commands = {"eval": Eval(a.swarmsim, a.source_dir, a.work_dir), "sweep": sweep,
                    "train": Train(a.swarmsim, a.source_dir, a.work_dir),
                    "collect": Collect(a.swarmsim, a.source_dir, a.work_dir, sweep.ref)}
        for name in wanted:
            cmd = commands[name]
            if name != "sweep":
                cmd.make_reference()
            kill_campaign(cmd, a.kills, rng, log)
            if a.no_disk:
                continue
            # Per-file limits that the config copies fit and the first big file does not.
            if name == "train":
                disk_full(cmd, 16 * 1024, log)  # the first dataset (~500 KB)
                disk_full(Refit(cmd), 40 * 1024, log)  # the student (~50 KB) after reading the datasets
            elif name == "collect":
                disk_full(cmd, 1024, log, keep_previous=True)  # results.csv, over an earlier one
            else:
                disk_full(cmd, 10 * 1024, log)  # the first trajectory (~14 KB)
    except Failure as e:
        print(f"FAILED: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
