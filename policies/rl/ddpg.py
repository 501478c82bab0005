#!/usr/bin/env python3
"""DDPG, and TD3 with --td3 1 (twin critics, target policy smoothing, delayed actor), CleanRL's
ddpg_continuous_action / td3_continuous_action in one file, on a swarmsim experiment: every drone
is one actor of a parameter-sharing batch, all drones' transitions go to one replay buffer.

    PYTHONPATH=build/python /usr/bin/python3 policies/rl/ddpg.py --exp experiments/street.yaml \
        --seed 1 --out runs/rl/ddpg_street_s1 --budget-steps 1000000
    swarmsim eval experiments/street.yaml --policy rl:runs/rl/ddpg_street_s1/actor.bin --episodes 20 --seed 0

The actor is deterministic, v_max * tanh(mu(features)); Gaussian exploration noise is added in
[-1, 1] action units while collecting. Critics read the same per-drone features and the action
(decentralised, no privileged state).
"""

import argparse
import os
import sys
import time

import numpy as np
import torch
import torch.nn.functional as Fn

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    common.add_common_args(p)
    p.add_argument("--td3", type=int, default=0, help="1: TD3 (twin critics, smoothing, delayed actor)")
    p.add_argument("--buffer-size", type=int, default=200_000, help="transitions (agent-steps) kept")
    p.add_argument("--batch-size", type=int, default=256)
    p.add_argument("--learning-starts", type=int, default=10_000, help="agent-steps of uniform actions first")
    p.add_argument("--updates-per-step", type=int, default=2, help="gradient steps per lockstep tick (E * N agent-steps)")
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--tau", type=float, default=0.005)
    p.add_argument("--lr", type=float, default=3e-4)
    p.add_argument("--exploration-noise", type=float, default=0.1)
    p.add_argument("--policy-noise", type=float, default=0.2, help="TD3 target smoothing")
    p.add_argument("--noise-clip", type=float, default=0.5)
    p.add_argument("--policy-frequency", type=int, default=2)
    p.add_argument("--reward-scale", type=float, default=1.0, help="rewards are multiplied by this for learning")
    p.add_argument("--hidden", type=int, nargs="+", default=[256, 256])
    p.add_argument("--report-steps", type=int, default=10_000)
    return p.parse_args(argv)


def main(argv=None):
    args = parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    common.seed_everything(args.seed)
    rng = np.random.default_rng(args.seed)
    name = "td3" if args.td3 else "ddpg"
    ckpt_path = os.path.join(args.out, "checkpoint.pt")
    ckpt = common.load_checkpoint(ckpt_path) if args.resume and os.path.exists(ckpt_path) else None
    env = common.SwarmEnv(args.exp, args.num_envs, args.seed, common.parse_overrides(args.set),
                          episodes_started=ckpt["episodes_started"] if ckpt else 0)
    B, F = env.B, env.F
    n_q = 2 if args.td3 else 1
    actor, actor_target = (common.mlp([F, *args.hidden, 3], "relu") for _ in range(2))
    qs = [common.mlp([F + 3, *args.hidden, 1], "relu") for _ in range(n_q)]
    q_targets = [common.mlp([F + 3, *args.hidden, 1], "relu") for _ in range(n_q)]
    actor_target.load_state_dict(actor.state_dict())
    for q, qt in zip(qs, q_targets):
        qt.load_state_dict(q.state_dict())
    q_opt = torch.optim.Adam([p for q in qs for p in q.parameters()], lr=args.lr)
    a_opt = torch.optim.Adam(actor.parameters(), lr=args.lr)
    obs_norm = common.FeatureNormalizer(F)
    replay = common.Replay(args.buffer_size, F)
    steps, grad_steps = 0, 0
    if ckpt:
        actor.load_state_dict(ckpt["actor"])
        actor_target.load_state_dict(ckpt["actor_target"])
        for k in range(n_q):
            qs[k].load_state_dict(ckpt["q"][k])
            q_targets[k].load_state_dict(ckpt["q_target"][k])
        q_opt.load_state_dict(ckpt["q_opt"])
        a_opt.load_state_dict(ckpt["a_opt"])
        obs_norm.rms.load(ckpt["obs_rms"])
        replay.load(ckpt["replay"])
        steps, grad_steps = ckpt["agent_steps"], ckpt["grad_steps"]
        common.set_rng_state(ckpt["rng"])
        rng.bit_generator.state = ckpt["np_rng"]
        print(f"resumed {ckpt_path} at {steps} agent-steps", flush=True)
    progress = common.Progress(args.out, resume_steps=steps if ckpt else None)

    def checkpoint():
        common.save_checkpoint(ckpt_path, {
            "actor": actor.state_dict(), "actor_target": actor_target.state_dict(), "q": [q.state_dict() for q in qs],
            "q_target": [q.state_dict() for q in q_targets], "q_opt": q_opt.state_dict(), "a_opt": a_opt.state_dict(),
            "obs_rms": obs_norm.rms.state(), "replay": replay.state(), "agent_steps": steps,
            "grad_steps": grad_steps, "rng": common.rng_state(), "np_rng": rng.bit_generator.state,
            "episodes_started": env.episodes_started, "args": vars(args)})
        common.export_actor(os.path.join(args.out, "actor.bin"), env, name, "relu", actor, obs_norm)

    def update():
        o, a, r, o2, d = replay.sample(args.batch_size, rng)
        o, o2 = torch.from_numpy(obs_norm(o)), torch.from_numpy(obs_norm(o2))
        a, r, d = torch.from_numpy(a), torch.from_numpy(r * args.reward_scale), torch.from_numpy(d)
        with torch.no_grad():
            a2 = torch.tanh(actor_target(o2))
            if args.td3:
                noise = (torch.randn_like(a2) * args.policy_noise).clamp(-args.noise_clip, args.noise_clip)
                a2 = (a2 + noise).clamp(-1, 1)
            x2 = torch.cat([o2, a2], -1)
            q_next = torch.min(torch.stack([qt(x2).squeeze(-1) for qt in q_targets]), 0).values
            target = r + args.gamma * (1 - d) * q_next
        x = torch.cat([o, a], -1)
        q_loss = sum(Fn.mse_loss(q(x).squeeze(-1), target) for q in qs)
        q_opt.zero_grad()
        q_loss.backward()
        q_opt.step()
        if grad_steps % (args.policy_frequency if args.td3 else 1) == 0:
            a_loss = -qs[0](torch.cat([o, torch.tanh(actor(o))], -1)).mean()
            a_opt.zero_grad()
            a_loss.backward()
            a_opt.step()
            with torch.no_grad():
                for net, tgt in [(actor, actor_target), *zip(qs, q_targets)]:
                    for p, pt in zip(net.parameters(), tgt.parameters()):
                        pt.mul_(1 - args.tau).add_(args.tau * p)

    start, last_ckpt, next_report = time.time(), time.time(), steps + args.report_steps
    collect_s = update_s = 0.0
    n_collect = n_update = 0
    while steps < args.budget_steps:
        if args.budget_minutes and time.time() - start > 60 * args.budget_minutes:
            break
        t0 = time.time()
        obs = env.obs
        if steps < args.learning_starts:
            act = rng.uniform(-1, 1, (B, 3)).astype(np.float32)
        else:
            with torch.no_grad():
                act = torch.tanh(actor(torch.from_numpy(obs_norm(obs)))).numpy()
            act = np.clip(act + rng.normal(0, args.exploration_noise, act.shape), -1, 1).astype(np.float32)
        obs_norm.rms.update(obs)
        nxt, reward, term, trunc, final, episodes = env.step(act)
        stored_next, done = common.transition_targets(nxt, final, term)
        replay.add(obs, act, reward, stored_next, done)
        progress.add(episodes)
        steps += B
        collect_s += time.time() - t0
        n_collect += B
        if steps >= args.learning_starts:
            t0 = time.time()
            for _ in range(args.updates_per_step):
                update()
                grad_steps += 1
            update_s += time.time() - t0
            n_update += args.updates_per_step * args.batch_size
        if steps >= next_report:
            next_report += args.report_steps
            progress.report(steps, f"collect {n_collect / max(collect_s, 1e-9):.0f}/s  "
                                   f"update {n_update / max(update_s, 1e-9):.0f} samples/s")
            collect_s = update_s = 0.0
            n_collect = n_update = 0
        if time.time() - last_ckpt > 60 * args.checkpoint_minutes:
            checkpoint()
            last_ckpt = time.time()
    checkpoint()
    print(f"wrote {os.path.join(args.out, 'actor.bin')}", flush=True)


if __name__ == "__main__":
    main()
