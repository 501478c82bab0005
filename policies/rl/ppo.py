#!/usr/bin/env python3
"""PPO (clipped surrogate, GAE, feature and reward normalisation), CleanRL's ppo_continuous_action
in one file, on a swarmsim experiment: every drone is one actor of a parameter-sharing batch.

    PYTHONPATH=build/python /usr/bin/python3 policies/rl/ppo.py --exp experiments/street.yaml \
        --seed 1 --out runs/rl/ppo_street_s1 --budget-steps 2000000
    swarmsim eval experiments/street.yaml --policy rl:runs/rl/ppo_street_s1/actor.bin --episodes 20 --seed 0

The Gaussian is over the pre-squash action u; the drone flies v_max * tanh(u) (the squash is part
of the environment here), and the exported deterministic actor flies v_max * tanh(mean).
The critic reads the same per-drone features as the actor (decentralised, no privileged state).
"""

import argparse
import os
import sys
import time

import numpy as np
import torch
from torch import nn

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    common.add_common_args(p)
    p.add_argument("--num-steps", type=int, default=128, help="ticks per rollout (times E * N actors)")
    p.add_argument("--lr", type=float, default=3e-4)
    p.add_argument("--anneal-lr", type=int, default=1)
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--gae-lambda", type=float, default=0.95)
    p.add_argument("--minibatches", type=int, default=8)
    p.add_argument("--update-epochs", type=int, default=10)
    p.add_argument("--clip-coef", type=float, default=0.2)
    p.add_argument("--ent-coef", type=float, default=0.0)
    p.add_argument("--vf-coef", type=float, default=0.5)
    p.add_argument("--max-grad-norm", type=float, default=0.5)
    p.add_argument("--init-logstd", type=float, default=-0.5, help="initial log std of the pre-squash Gaussian")
    p.add_argument("--hidden", type=int, nargs="+", default=[64, 64])
    return p.parse_args(argv)


class Agent(nn.Module):
    def __init__(self, features: int, hidden, init_logstd: float):
        super().__init__()
        self.critic = common.mlp([features, *hidden, 1], "tanh", last_std=1.0)
        self.actor_mean = common.mlp([features, *hidden, 3], "tanh", last_std=0.01)
        self.actor_logstd = nn.Parameter(torch.full((1, 3), init_logstd))

    def value(self, x):
        return self.critic(x).squeeze(-1)

    def act(self, x, u=None):
        mean = self.actor_mean(x)
        dist = torch.distributions.Normal(mean, self.actor_logstd.expand_as(mean).exp())
        if u is None:
            u = dist.sample()
        return u, dist.log_prob(u).sum(-1), dist.entropy().sum(-1), self.value(x)


def update(agent, opt, args, b_obs, b_u, b_logp, b_adv, b_ret):
    """args.update_epochs passes of minibatch steps on the clipped surrogate and the value loss."""
    batch = len(b_obs)
    mb = batch // args.minibatches
    for _ in range(args.update_epochs):
        perm = torch.randperm(batch)
        for k in range(0, batch, mb):
            idx = perm[k:k + mb]
            _, logp, ent, v = agent.act(b_obs[idx], b_u[idx])
            ratio = (logp - b_logp[idx]).exp()
            a = b_adv[idx]
            a = (a - a.mean()) / (a.std() + 1e-8)
            pg = torch.max(-a * ratio, -a * ratio.clamp(1 - args.clip_coef, 1 + args.clip_coef)).mean()
            vloss = 0.5 * ((v - b_ret[idx]) ** 2).mean()
            loss = pg - args.ent_coef * ent.mean() + args.vf_coef * vloss
            opt.zero_grad()
            loss.backward()
            nn.utils.clip_grad_norm_(agent.parameters(), args.max_grad_norm)
            opt.step()


def main(argv=None):
    args = parse_args(argv)
    run = common.Run(args)
    env, ckpt, ckpt_path = run.env, run.ckpt, run.ckpt_path
    B, F, T = env.B, env.F, args.num_steps
    batch = B * T
    agent = Agent(F, args.hidden, args.init_logstd)
    opt = torch.optim.Adam(agent.parameters(), lr=args.lr, eps=1e-5)
    obs_norm = common.FeatureNormalizer(F)
    ret_rms = common.RunningMeanStd()  # of the discounted return: rewards are divided by its std
    disc_ret = np.zeros(B)
    steps, updates = 0, 0
    if ckpt:
        agent.load_state_dict(ckpt["agent"])
        opt.load_state_dict(ckpt["optimizer"])
        obs_norm.rms.load(ckpt["obs_rms"])
        ret_rms.load(ckpt["ret_rms"])
        steps, updates = ckpt["agent_steps"], ckpt["updates"]
        common.set_rng_state(ckpt["rng"])
        print(f"resumed {ckpt_path} at {steps} agent-steps", flush=True)
    progress = common.Progress(args.out, resume_steps=steps if ckpt else None)
    total_updates = max(1, args.budget_steps // batch)

    def checkpoint():
        common.save_checkpoint(ckpt_path, {
            "agent": agent.state_dict(), "optimizer": opt.state_dict(), "obs_rms": obs_norm.rms.state(),
            "ret_rms": ret_rms.state(), "agent_steps": steps, "updates": updates, "rng": common.rng_state(),
            "episodes_started": env.episodes_started, "args": vars(args), "stages": run.stages})
        common.export_actors(args, steps, env, "ppo", "tanh", agent.actor_mean, obs_norm)

    obs_buf = np.zeros((T, B, F), np.float32)
    u_buf = torch.zeros((T, B, 3))
    logp_buf = torch.zeros((T, B))
    rew_buf = np.zeros((T, B))
    done_buf = np.zeros((T, B))
    val_buf = torch.zeros((T, B))
    clock = common.Clock(args)
    next_obs = obs_norm(env.obs, update=True)
    next_done = np.zeros(B)
    collect_s = update_s = 0.0
    while updates < total_updates and not clock.out_of_time():
        if args.anneal_lr:
            opt.param_groups[0]["lr"] = args.lr * (1.0 - updates / total_updates)
        t0 = time.time()
        for t in range(T):
            obs_buf[t] = next_obs
            done_buf[t] = next_done
            with torch.no_grad():
                u, logp, _, v = agent.act(torch.from_numpy(next_obs))
            u_buf[t], logp_buf[t], val_buf[t] = u, logp, v
            raw, reward, term, trunc, final, episodes = env.step(torch.tanh(u).numpy())
            if final is not None:  # a truncated actor's return continues past the cut: bootstrap it
                cut = final[0] & trunc & ~term
                if cut.any():
                    with torch.no_grad():
                        fv = agent.value(torch.from_numpy(obs_norm(final[1][cut])))
                    reward = reward.copy()
                    reward[cut] += args.gamma * fv.numpy() * np.sqrt(ret_rms.var + 1e-8)
            done = (term | trunc).astype(np.float64)
            disc_ret = disc_ret * args.gamma + reward
            ret_rms.update(disc_ret)
            disc_ret *= 1.0 - done
            rew_buf[t] = np.clip(reward / np.sqrt(ret_rms.var + 1e-8), -10, 10)
            next_obs, next_done = obs_norm(raw, update=True), done
            progress.add(episodes)
        steps += batch
        collect_s += time.time() - t0

        t0 = time.time()
        with torch.no_grad():  # GAE
            next_value = agent.value(torch.from_numpy(next_obs)).numpy()
            vals = val_buf.numpy()
            adv = np.zeros((T, B))
            last = np.zeros(B)
            for t in reversed(range(T)):
                nonterminal = 1.0 - (next_done if t == T - 1 else done_buf[t + 1])
                nv = next_value if t == T - 1 else vals[t + 1]
                delta = rew_buf[t] + args.gamma * nv * nonterminal - vals[t]
                last = delta + args.gamma * args.gae_lambda * nonterminal * last
                adv[t] = last
            returns = adv + vals
        b_obs = torch.from_numpy(obs_buf.reshape(batch, F))
        b_u, b_logp = u_buf.reshape(batch, 3), logp_buf.reshape(batch)
        b_adv = torch.from_numpy(adv.reshape(batch)).float()
        b_ret = torch.from_numpy(returns.reshape(batch)).float()
        update(agent, opt, args, b_obs, b_u, b_logp, b_adv, b_ret)
        updates += 1
        update_s += time.time() - t0
        progress.report(steps, f"std {agent.actor_logstd.exp().mean().item():.3f}  "
                               f"collect {batch / max(collect_s, 1e-9):.0f}/s  update {batch / max(update_s, 1e-9):.0f}/s")
        collect_s = update_s = 0.0
        if clock.checkpoint_due():
            checkpoint()
    checkpoint()
    print(f"wrote {os.path.join(args.out, 'actor.bin')}", flush=True)


if __name__ == "__main__":
    main()
