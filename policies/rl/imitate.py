#!/usr/bin/env python3
"""Can the actors' input fly a scene at all? DAgger (Ross et al. 2011) of the trainers' actor MLP
on the privileged NMPC expert's labels: in round 0 the expert flies, in every later round the MLP
flies and the expert labels each of its agent-steps, and the MLP is refit from scratch on all the
labels so far. A probe of a feature layout, minutes per answer, not a baseline: no RL row ever
sees the expert.

    PYTHONPATH=build/python /usr/bin/python3 policies/rl/imitate.py --exp experiments/forest.yaml \
        --features altitude=true --features depth_width=32 --seed 9 --rounds 4 --out runs/rl/imitate_w32
    swarmsim eval experiments/forest.yaml --policy rl:runs/rl/imitate_w32/round_3.bin --seed 500 --episodes 8

Each round's fit is OUT/round_<k>.bin, an actor file that `swarmsim eval` and selection.py fly;
OUT/rounds.csv has, per round, who flew, the training episodes that ended, their successes and
crashes, and the labels. Features are normalised as the trainers do, with round 0's statistics.
"""

import argparse
import csv
import os
import sys
import time

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--exp", default="experiments/forest.yaml", help="experiment YAML")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="experiment override")
    p.add_argument("--features", action="append", default=[], metavar="KEY=VALUE",
                   help="a key of the features observation's layout (policies/features.hpp)")
    p.add_argument("--seed", type=int, default=1, help="training episode seeds, as the trainers'")
    p.add_argument("--out", required=True, help="folder: round_<k>.bin, rounds.csv")
    p.add_argument("--num-envs", type=int, default=8, help="episodes stepped in lockstep")
    p.add_argument("--rounds", type=int, default=4, help="rounds flown by the MLP after the expert's")
    p.add_argument("--episodes", type=int, default=16, help="training episodes each round flies")
    p.add_argument("--hidden", type=int, nargs="+", default=[128, 128], help="the trainers' actor")
    p.add_argument("--epochs", type=int, default=8, help="passes over all labels at each refit")
    return p.parse_args(argv)


def fly(env, act, episodes):
    """Steps env until `episodes` episodes have ended; act(obs) gives the actions (None: the
    expert's). Returns the features, the expert's labels and the ended episodes."""
    xs, ys, ended = [], [], []
    while len(ended) < episodes:
        obs, label = env.obs.copy(), env.expert_actions()
        xs.append(obs)
        ys.append(label)
        ended += env.step(label if act is None else act(obs))[5]
    return np.concatenate(xs), np.concatenate(ys), ended


def fit(x, y, hidden, epochs):
    """The actor MLP refit from scratch: squared error of tanh(net(x)) against the labels."""
    net = common.mlp([x.shape[1], *hidden, 3], "relu")
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    x, y = torch.from_numpy(x), torch.from_numpy(y)
    rng = np.random.default_rng(0)
    for _ in range(epochs):
        perm = rng.permutation(len(x))
        for i in range(0, len(x), 256):
            b = perm[i:i + 256]
            loss = ((torch.tanh(net(x[b])) - y[b]) ** 2).sum(-1).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
    return net


def main(argv=None):
    args = parse_args(argv)
    torch.manual_seed(0)
    torch.set_num_threads(1)
    os.makedirs(args.out, exist_ok=True)
    env = common.SwarmEnv(args.exp, args.num_envs, args.seed, common.parse_overrides(args.set),
                          features=common.parse_overrides(args.features))
    norm = common.FeatureNormalizer(env.F)  # the trainers' normaliser, frozen after round 0
    X, Y, net, rows = [], [], None, []
    for k in range(args.rounds + 1):
        t0 = time.time()
        act = None if net is None else lambda obs: torch.tanh(net(torch.from_numpy(norm(obs)))).detach().numpy()
        x, y, ended = fly(env, act, args.episodes)
        X.append(x)
        Y.append(y)
        if k == 0:
            norm(x, update=True)
        net = fit(norm(np.concatenate(X)), np.concatenate(Y), args.hidden, args.epochs)
        common.export_actor(os.path.join(args.out, f"round_{k}.bin"), env, "imitate", "relu", net, norm)
        rows.append({"round": k, "flown_by": "expert" if k == 0 else "mlp", "episodes": len(ended),
                     "successes": sum(e["success"] for e in ended), "crashes": sum(e["crashes"] for e in ended),
                     "labels": len(x), "aggregate": sum(map(len, X)), "wall_s": round(time.time() - t0, 1)})
        print(" ".join(f"{key} {v}" for key, v in rows[-1].items()), flush=True)
        with open(os.path.join(args.out, "rounds.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)


if __name__ == "__main__":
    main()
