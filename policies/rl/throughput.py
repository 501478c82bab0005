#!/usr/bin/env python3
"""Training throughput of the RL baselines against the engine's own step throughput on the same
observations, one thread, in one run:

    PYTHONPATH=build/python OMP_WAIT_POLICY=passive /usr/bin/python3 policies/rl/throughput.py \
        [--exp experiments/street.yaml] [--num-envs 8] [--steps 40]

Rows (items/s):
- engine: `swarmsim bench --policy goal` with frames rendered (the C++ tick alone), agent-steps/s
- collect: SwarmEnv.step with the PPO actor choosing every action from the features
  observation (render, features, Python, torch forward), agent-steps/s
- ppo update: one PPO update of a rollout (10 epochs x 8 minibatches), agent-steps of rollout/s
- sac update, ddpg update: gradient steps of batch 256 at the trainers' default sizes, samples/s
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import ppo  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.path.join(ROOT, "build", "experiments", "swarmsim")


def engine_rate(exp, envs, steps):
    out = subprocess.run([CLI, "bench", exp, "--episodes", str(envs), "--steps", str(steps), "--policy", "goal",
                          "--threads", "1", "--set", "sensors.render=always", "--set", "sim.stop_on_crash=false",
                          "--warmup", "1"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])["agent_steps_per_s"]


def off_policy_rate(trainer, F, batches):
    """Gradient steps of a trainer's update on random transitions, timed by its own main loop's
    code: a short run with learning_starts = 0 on a tiny experiment would time the engine too, so
    the update is rebuilt here from the same modules."""
    import torch.nn.functional as Fn
    import ddpg
    import sac
    hidden = (sac if trainer == "sac" else ddpg).parse_args(["--out", "unused"]).hidden
    if trainer == "sac":
        actor = sac.Actor(F, hidden)
    else:
        actor = common.mlp([F, *hidden, 3], "relu")
    qs = [common.mlp([F + 3, *hidden, 1], "relu") for _ in range(2)]
    opt = torch.optim.Adam([p for q in qs for p in q.parameters()] + list(actor.parameters()), lr=3e-4)
    o = torch.randn(256, F)
    a = torch.rand(256, 3) * 2 - 1
    r = torch.randn(256)
    t0 = time.time()
    for _ in range(batches):
        with torch.no_grad():
            a2 = actor.sample(o)[0] if trainer == "sac" else torch.tanh(actor(o))
            target = r + 0.99 * torch.min(*(q(torch.cat([o, a2], -1)).squeeze(-1) for q in qs))
        q_loss = sum(Fn.mse_loss(q(torch.cat([o, a], -1)).squeeze(-1), target) for q in qs)
        pa = actor.sample(o)[0] if trainer == "sac" else torch.tanh(actor(o))
        a_loss = -qs[0](torch.cat([o, pa], -1)).mean()
        opt.zero_grad()
        (q_loss + a_loss).backward()
        opt.step()
    return 256 * batches / (time.time() - t0)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--exp", default=os.path.join(ROOT, "experiments", "street.yaml"))
    p.add_argument("--num-envs", type=int, default=8)
    p.add_argument("--steps", type=int, default=40, help="lockstep ticks timed")
    args = p.parse_args()
    common.seed_everything(0)
    env = common.SwarmEnv(args.exp, args.num_envs, 0, {"sim.stop_on_crash": "false"})
    agent = ppo.Agent(env.F, [64, 64], -0.5)
    norm = common.FeatureNormalizer(env.F)
    rows = [("engine (swarmsim bench, goal, frames)", "agent-steps/s", engine_rate(args.exp, args.num_envs, args.steps))]
    t0 = time.time()
    obs_buf = []
    for _ in range(args.steps):
        x = norm(env.obs, update=True)
        obs_buf.append(x)
        with torch.no_grad():
            u = agent.act(torch.from_numpy(x))[0]
        env.step(torch.tanh(u).numpy())
    rows.append(("collect (SwarmEnv + PPO actor)", "agent-steps/s", env.B * args.steps / (time.time() - t0)))
    with tempfile.TemporaryDirectory() as out:  # one PPO update of a 128-tick rollout
        argv = ["--exp", args.exp, "--out", out, "--num-envs", str(args.num_envs), "--num-steps", "128"]
        a = ppo.parse_args(argv)
        batch = env.B * a.num_steps
        obs = torch.from_numpy(np.concatenate(obs_buf * (a.num_steps // len(obs_buf) + 1))[:batch])
        with torch.no_grad():
            u, logp, _, _ = agent.act(obs)
        adv, ret = torch.randn(batch), torch.randn(batch)
        opt = torch.optim.Adam(agent.parameters(), lr=a.lr, eps=1e-5)
        t0 = time.time()
        ppo.update(agent, opt, a, obs, u, logp, adv, ret)
        rows.append(("ppo update (10 epochs x 8 minibatches)", "rollout agent-steps/s", batch / (time.time() - t0)))
    rows.append(("sac update (batch 256, its default hidden layers)", "samples/s", off_policy_rate("sac", env.F, 100)))
    rows.append(("ddpg/td3 update (batch 256, its default hidden layers)", "samples/s", off_policy_rate("ddpg", env.F, 100)))
    print(f"{os.path.basename(args.exp)}, E={args.num_envs} x {env.N} drones, {args.steps} ticks, 1 thread")
    print("| workload | unit | items/s |\n| --- | --- | ---: |")
    for name, unit, rate in rows:
        print(f"| {name} | {unit} | {rate:.0f} |")


if __name__ == "__main__":
    main()
