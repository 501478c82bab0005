#!/usr/bin/env python3
"""Python-driven step throughput against `swarmsim bench` on the same workload, in one run.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_step.py [--steps 40] [--repeat 3]

Workloads: the paper's (forest, 5 drones, both frames, E = 8), an RL learner's (detections, depth
and IMU, not the gray pixels: whole gray frames, then only the drones' footprints, issue 26) and
a state-only one (no frames, E = 64, where the per-step overhead of Python shows most). All drive
the `goal` policy through VecEnv.act + VecEnv.step; `swarmsim bench` runs the same ticks in C++
(timed ticks only) with the same sensors.gray_frame.
"""
import argparse
import json
import os
import subprocess
import time

import swarmsim

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLI = os.path.join(ROOT, "build", "experiments", "swarmsim")
FOREST = os.path.join(ROOT, "experiments", "forest.yaml")
RL = ["depth", "detections", "imu", "direction"]
# name, episodes, observations, sensors.render, sensors.gray_frame (the gray observation reads
# whole frames whatever the key says; the C++ side is told so)
WORKLOADS = [
    ("paper: 5 drones, gray + depth, E=8", 8, ["gray"] + RL, "always", "full"),
    ("RL: detections + depth, whole gray frames, E=8", 8, RL, "always", "full"),
    ("RL: detections + depth, drone footprints, E=8", 8, RL, "always", "auto"),
    ("state only, no frames, E=64", 64, ["state", "direction"], "auto", "auto"),
]


def cpp(envs, render, gray_frame, steps, threads):
    out = subprocess.run([CLI, "bench", FOREST, "--episodes", str(envs), "--steps", str(steps), "--policy", "goal",
                          "--threads", str(threads), "--set", f"sensors.render={render}", "--set",
                          f"sensors.gray_frame={gray_frame}", "--set", "sim.stop_on_crash=false", "--warmup", "1"],
                         check=True, capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])["agent_steps_per_s"]


def py(envs, observations, render, gray_frame, steps, threads):
    exp = swarmsim.Experiment(FOREST, overrides={"sensors.render": render, "sensors.gray_frame": gray_frame,
                                                 "sim.stop_on_crash": False})
    env = swarmsim.VecEnv(exp, num_envs=envs, seed=exp.seed, threads=threads, observations=observations)
    goal = swarmsim.policy("goal", exp)
    for warm in (True, False):
        env.reset()
        t0 = time.perf_counter()
        for _ in range(steps):
            env.step(env.act(goal))
        wall = time.perf_counter() - t0
    return steps * envs * env.num_agents / wall


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    print("| workload | C++ agent-steps/s | Python agent-steps/s | ratio |\n| --- | --- | --- | --- |")
    for name, envs, observations, render, gray_frame in WORKLOADS:
        c = max(cpp(envs, render, gray_frame, a.steps, a.threads) for _ in range(a.repeat))
        p = max(py(envs, observations, render, gray_frame, a.steps, a.threads) for _ in range(a.repeat))
        print(f"| {name} | {c:.0f} | {p:.0f} | {p / c:.3f} |", flush=True)


if __name__ == "__main__":
    main()
