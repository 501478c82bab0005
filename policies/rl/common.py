"""What the three trainers (ppo.py, sac.py, ddpg.py) share: the swarm as a batch of
parameter-sharing actors, normalisers, the actor MLP and its export to the C++ actor file
(`swarmsim eval EXP --policy rl:FILE`), atomic checkpoints and the learning-curve log.

Every drone is one actor of the batch: it sees only its own `features` observation (computed in
C++ by policies::FeatureEncoder: IMU, direction, the largest detected boxes, the pooled depth;
never privileged state) and all drones share one set of parameters. Critics read the same
features (decentralised), so nothing privileged enters training either.
"""

from __future__ import annotations

import copy
import csv
import json
import os
import random
import shutil
import signal
import time

import numpy as np
import torch
from torch import nn

import swarmsim
from swarmsim import _core

# Training episodes start from seed TRAIN_SEED_BASE + 100000 * seed + k: never the evaluation
# seeds 0-19 nor the selection seeds 500-519.
TRAIN_SEED_BASE = 1_000_000
CLIP = 10.0  # normalised features are clamped to [-CLIP, CLIP], in training and in the C++ actor


def seed_everything(seed: int) -> None:
    random.seed(seed)
    np.random.seed(seed)
    torch.manual_seed(seed)
    torch.set_num_threads(1)


def parse_overrides(items) -> dict:
    """["sim.t_max=60", ...] -> {"sim.t_max": "60"} for swarmsim.Experiment."""
    out = {}
    for item in items or []:
        key, _, value = item.partition("=")
        out[key] = value
    return out


class SwarmEnv:
    """E episodes of N drones as a batch of B = E * N actors, each acting on its own features.

    Actions are in [-1, 1]^3 per actor, scaled by the experiment's v_max (the C++ actor's
    action_scale). step() returns per actor: next features (already the new episode's where an
    episode ended: same-step autoreset), reward, terminated, truncated, and the terminal features
    of the actors whose episode ended (for bootstrapping truncations).
    """

    def __init__(self, exp_path: str, num_envs: int, seed: int, overrides=None, features=None,
                 episodes_started: int = 0):
        self.exp = swarmsim.Experiment(exp_path, overrides=overrides or {})
        self.exp_path = exp_path
        self.overrides = dict(overrides or {})
        first = TRAIN_SEED_BASE + 100_000 * seed + episodes_started
        self.env = swarmsim.VecEnv(self.exp, num_envs=num_envs, seed=first, threads=1,
                                   observations=["features"], features=features)
        self.layout = self.env.feature_layout
        self.E, self.N = self.env.num_envs, self.env.num_agents
        self.B = self.E * self.N
        self.scale = self.exp.v_max
        self.episodes_started = episodes_started + self.E
        obs, _ = self.env.reset()
        self.obs = obs["features"].reshape(self.B, -1).copy()
        self.F = self.obs.shape[1]
        self.returns = np.zeros(self.E)  # running episode return, mean over the env's agents
        self.finished = 0  # episodes of env.metrics() already reported

    def step(self, actions: np.ndarray):
        a = np.clip(actions, -1.0, 1.0).reshape(self.E, self.N, 3) * self.scale
        obs, reward, terminated, truncated, info = self.env.step(a)
        reward = reward.reshape(self.B)
        self.returns += reward.reshape(self.E, self.N).mean(axis=1)
        final = None
        episodes = []
        if "final_obs" in info:
            ended = info["_final_obs"]
            final = np.repeat(ended, self.N), info["final_obs"]["features"].reshape(self.B, -1)
            metrics = self.env.metrics()["episodes"]
            new = metrics[self.finished:]
            self.finished = len(metrics)
            for e in np.flatnonzero(ended):
                episodes.append({"return": float(self.returns[e])})
                self.returns[e] = 0.0
            for ep, m in zip(episodes, new):  # same order: both in the order the episodes ended
                ep["success"] = bool(m["success"])
                ep["crashes"] = int(m["crashes"])
            self.episodes_started += int(ended.sum())
        self.obs = obs["features"].reshape(self.B, -1).copy()
        return self.obs, reward, terminated.reshape(self.B), truncated.reshape(self.B), final, episodes

    def expert_actions(self) -> np.ndarray:
        """The privileged NMPC expert's command for every actor now, in action units (B, 3): labels
        for imitate.py only, never a trainer's input."""
        return np.clip(self.env.expert_actions().reshape(self.B, 3) / self.scale, -1.0, 1.0).astype(np.float32)


class RunningMeanStd:
    """Running mean and variance (Welford over batches), float64; state as plain arrays."""

    def __init__(self, shape=()):
        self.mean = np.zeros(shape)
        self.var = np.ones(shape)
        self.count = 1e-4

    def update(self, x: np.ndarray) -> None:
        mean, var, n = x.mean(axis=0), x.var(axis=0), x.shape[0]
        delta = mean - self.mean
        total = self.count + n
        self.mean = self.mean + delta * n / total
        self.var = (self.var * self.count + var * n + delta ** 2 * self.count * n / total) / total
        self.count = total

    def std(self) -> np.ndarray:
        return np.sqrt(self.var + 1e-8)

    def state(self) -> dict:
        return {"mean": self.mean, "var": self.var, "count": self.count}

    def load(self, s: dict) -> None:
        self.mean, self.var, self.count = s["mean"], s["var"], s["count"]


class FeatureNormalizer:
    """clamp((x - mean) / std, -CLIP, CLIP) with the statistics frozen as float32 at use, the
    numbers the exported C++ actor applies."""

    def __init__(self, size: int):
        self.rms = RunningMeanStd((size,))

    def stats(self):
        return self.rms.mean.astype(np.float32), self.rms.std().astype(np.float32)

    def __call__(self, x: np.ndarray, update: bool = False) -> np.ndarray:
        if update:
            self.rms.update(x)
        mean, std = self.stats()
        return np.clip((x - mean) / std, -CLIP, CLIP).astype(np.float32)


def mlp(sizes, activation: str, last_std: float | None = None) -> nn.Sequential:
    """Linear layers of `sizes` with `activation` between them (orthogonal init as CleanRL's PPO
    when last_std is given, torch's default otherwise)."""
    act = {"tanh": nn.Tanh, "relu": nn.ReLU}[activation]
    layers = []
    for k in range(len(sizes) - 1):
        lin = nn.Linear(sizes[k], sizes[k + 1])
        if last_std is not None:
            nn.init.orthogonal_(lin.weight, last_std if k == len(sizes) - 2 else np.sqrt(2))
            nn.init.constant_(lin.bias, 0.0)
        layers.append(lin)
        if k < len(sizes) - 2:
            layers.append(act())
    return nn.Sequential(*layers)


def linear_layers(net: nn.Sequential):
    return [m for m in net if isinstance(m, nn.Linear)]


def export_actor(path: str, env: SwarmEnv, algorithm: str, activation: str, net: nn.Sequential,
                 normalizer: FeatureNormalizer) -> None:
    """The deterministic actor scale * tanh(net(normalised features)) as a C++ actor file."""
    layers = linear_layers(net)
    sizes = [layers[0].in_features] + [lin.out_features for lin in layers]
    params = []
    for lin in layers:
        params.append(lin.weight.detach().cpu().float().numpy().reshape(-1))  # (out, in) row-major
        params.append(lin.bias.detach().cpu().float().numpy())
    mean, std = normalizer.stats()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    _core.save_actor(path, env.exp, env.layout, algorithm, activation, sizes, float(env.scale), CLIP,
                     mean.tolist(), std.tolist(), np.concatenate(params).tolist())


def export_actors(args, agent_steps: int, env: SwarmEnv, algorithm: str, activation: str, net: nn.Sequential,
                  normalizer: FeatureNormalizer, name: str = "actor") -> None:
    """OUT/<name>.bin, the latest actor, and OUT/actors/<name>_<agent_steps>.bin beside the earlier
    ones, so a checkpoint can be chosen on selection seeds after the run."""
    latest = os.path.join(args.out, f"{name}.bin")
    export_actor(latest, env, algorithm, activation, net, normalizer)
    if args.keep_actors:
        os.makedirs(os.path.join(args.out, "actors"), exist_ok=True)
        shutil.copyfile(latest, os.path.join(args.out, "actors", f"{name}_{agent_steps}.bin"))


class TorchActor:
    """An actor file read back into PyTorch (float64): the reference the C++ actor is checked against."""

    def __init__(self, path: str):
        a = _core.load_actor(path)
        self.sizes, self.activation, self.scale = a["sizes"], a["activation"], a["action_scale"]
        self.clip = float(a["clip"])
        self.mean = torch.tensor(a["mean"], dtype=torch.float64)
        self.std = torch.tensor(a["std"], dtype=torch.float64)
        self.net = mlp(self.sizes, self.activation).double()
        p, at = torch.tensor(a["params"], dtype=torch.float64), 0
        with torch.no_grad():
            for lin in linear_layers(self.net):
                n = lin.weight.numel()
                lin.weight.copy_(p[at:at + n].reshape(lin.weight.shape))
                at += n
                lin.bias.copy_(p[at:at + lin.out_features])
                at += lin.out_features

    def __call__(self, features: np.ndarray) -> np.ndarray:
        x = torch.as_tensor(np.asarray(features, dtype=np.float32)).double()
        x = ((x - self.mean) / self.std).clamp(-self.clip, self.clip)
        with torch.no_grad():
            return (self.scale * torch.tanh(self.net(x))).numpy()


def save_checkpoint(path: str, state: dict) -> None:
    """torch.save to a temporary file, then rename: a crash never leaves half a checkpoint."""
    tmp = path + ".tmp"
    torch.save(state, tmp)
    os.replace(tmp, path)


def load_checkpoint(path: str) -> dict:
    try:
        return torch.load(path, weights_only=False)
    except Exception as e:  # torch raises several kinds for a truncated or foreign file
        raise SystemExit(f"{path}: not a checkpoint written by these trainers ({type(e).__name__}: {e})") from None


class Run:
    """A trainer's run folder and environment: OUT/checkpoint.pt (loaded with --resume when it
    exists) and the swarm, whose episodes continue after the ones the checkpoint had started."""

    def __init__(self, args):
        os.makedirs(args.out, exist_ok=True)
        seed_everything(args.seed)
        self.ckpt_path = os.path.join(args.out, "checkpoint.pt")
        self.ckpt = load_checkpoint(self.ckpt_path) if args.resume and os.path.exists(self.ckpt_path) else None
        saved = self.ckpt.get("args", {}) if self.ckpt else {}
        if "features" in saved and saved["features"] != args.features:  # the networks' input width
            raise SystemExit(f"{self.ckpt_path}: trained with --features {saved['features']}, "
                             f"resumed with {args.features}; resume with the same")
        self.env = SwarmEnv(args.exp, args.num_envs, args.seed, parse_overrides(args.set),
                            features=parse_overrides(args.features),
                            episodes_started=self.ckpt["episodes_started"] if self.ckpt else 0)
        self.stages = training_stages(self.ckpt, args)
        with open(os.path.join(args.out, "stages.json"), "w") as f:
            json.dump(self.stages, f, indent=1)


def training_stages(ckpt: dict | None, args) -> list[dict]:
    """The experiments a run has trained on, each from the agent-steps it started at. A resume with
    another --exp or --set (a curriculum: a sparse forest first, then the paper's) starts a stage;
    one that changes nothing continues the last. Checkpoints written before stages were kept had one."""
    here = {"exp": args.exp, "set": list(args.set)}
    if not ckpt:
        return [{"from_agent_steps": 0, **here}]
    saved = ckpt.get("args", {})
    stages = ckpt.get("stages") or [{"from_agent_steps": 0, "exp": saved.get("exp"), "set": list(saved.get("set", []))}]
    last = stages[-1]
    if (last["exp"], last["set"]) == (here["exp"], here["set"]):
        return stages
    if last["from_agent_steps"] == ckpt["agent_steps"]:  # the last stage never trained: replace it
        stages = stages[:-1]
    return stages + [{"from_agent_steps": ckpt["agent_steps"], **here}]


def rng_state() -> dict:
    return {"torch": torch.get_rng_state(), "numpy": np.random.get_state(), "python": random.getstate()}


def set_rng_state(s: dict) -> None:
    torch.set_rng_state(s["torch"])
    np.random.set_state(s["numpy"])
    random.setstate(s["python"])


class Progress:
    """The learning curve (CSV, one row per report) and a progress line on stdout."""

    FIELDS = ["agent_steps", "episodes", "return", "success", "crash", "agent_steps_per_s", "wall_s"]

    def __init__(self, out: str, resume_steps: int | None = None, window: int = 20):
        self.path = os.path.join(out, "curve.csv")
        self.window = window
        self.recent: list[dict] = []
        rows = []
        if resume_steps is not None and os.path.exists(self.path):
            with open(self.path) as f:  # keep the rows up to the checkpoint: the rest is redone
                rows = [r for r in csv.DictReader(f) if int(r["agent_steps"]) <= resume_steps]
        with open(self.path, "w", newline="") as f:
            w = csv.DictWriter(f, self.FIELDS)
            w.writeheader()
            w.writerows(rows)
        self.t0 = time.time()
        self.episodes = int(rows[-1]["episodes"]) if rows else 0
        self.wall0 = float(rows[-1]["wall_s"]) if rows else 0.0
        self.last_steps = resume_steps or 0
        self.last_t = self.t0

    def add(self, episodes) -> None:
        self.recent = (self.recent + list(episodes))[-self.window:]
        self.episodes += len(episodes)

    def report(self, agent_steps: int, extra: str = "") -> dict:
        now = time.time()
        rate = (agent_steps - self.last_steps) / max(now - self.last_t, 1e-9)
        self.last_steps, self.last_t = agent_steps, now
        mean = lambda k: float(np.mean([e[k] for e in self.recent])) if self.recent else float("nan")
        row = {"agent_steps": agent_steps, "episodes": self.episodes, "return": mean("return"),
               "success": mean("success"), "crash": mean("crashes"), "agent_steps_per_s": rate,
               "wall_s": self.wall0 + now - self.t0}
        with open(self.path, "a", newline="") as f:
            csv.DictWriter(f, self.FIELDS).writerow(row)
        print(f"agent-steps {agent_steps:>9d}  episodes {self.episodes:>5d}  return {row['return']:9.2f}  "
              f"success {row['success']:.2f}  crash {row['crash']:.2f}  agent-steps/s {rate:7.1f}  {extra}",
              flush=True)
        return row


def add_common_args(p) -> None:
    p.add_argument("--exp", default="experiments/street.yaml", help="experiment YAML")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="experiment override for training (e.g. sim.t_max=60); the actor's sensors are recorded")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--out", required=True, help="run folder: checkpoint.pt, curve.csv, actor.bin")
    p.add_argument("--budget-steps", type=int, default=1_000_000, help="agent-steps to train for")
    p.add_argument("--budget-minutes", type=float, default=0.0, help="stop after this wall time too (0: no limit)")
    p.add_argument("--num-envs", type=int, default=8, help="episodes stepped in lockstep")
    p.add_argument("--checkpoint-minutes", type=float, default=5.0)
    p.add_argument("--resume", action="store_true", help="continue from OUT/checkpoint.pt")
    p.add_argument("--keep-actors", type=int, default=1,
                   help="1: every checkpoint also writes OUT/actors/actor_<agent-steps>.bin (for selection)")
    p.add_argument("--features", action="append", default=[], metavar="KEY=VALUE",
                   help="a key of the features observation's layout (policies/features.hpp), e.g. altitude=true")


class Replay:
    """A ring buffer of per-actor transitions (raw features: normalised when sampled, with the
    statistics of that moment), for the off-policy trainers."""

    def __init__(self, capacity: int, features: int):
        self.obs = np.zeros((capacity, features), np.float32)
        self.next_obs = np.zeros((capacity, features), np.float32)
        self.act = np.zeros((capacity, 3), np.float32)
        self.rew = np.zeros(capacity, np.float32)
        self.done = np.zeros(capacity, np.float32)
        self.capacity, self.size, self.at = capacity, 0, 0

    def add(self, obs, act, rew, next_obs, done) -> None:
        for k in range(len(obs)):  # a batch may wrap around the ring
            i = self.at
            self.obs[i], self.act[i], self.rew[i], self.next_obs[i], self.done[i] = obs[k], act[k], rew[k], next_obs[k], done[k]
            self.at = (i + 1) % self.capacity
            self.size = min(self.size + 1, self.capacity)

    def sample(self, n: int, rng: np.random.Generator):
        idx = rng.integers(0, self.size, n)
        return self.obs[idx], self.act[idx], self.rew[idx], self.next_obs[idx], self.done[idx]

    def state(self) -> dict:
        s = slice(0, self.size)
        return {"obs": self.obs[s], "next_obs": self.next_obs[s], "act": self.act[s], "rew": self.rew[s],
                "done": self.done[s], "at": self.at}

    def load(self, s: dict) -> None:
        n = len(s["rew"])
        self.obs[:n], self.next_obs[:n], self.act[:n], self.rew[:n], self.done[:n] = (
            s["obs"], s["next_obs"], s["act"], s["rew"], s["done"])
        self.size, self.at = n, s["at"]


def transition_targets(env_obs_next: np.ndarray, final, term: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The next features to store per actor (the terminal ones where its episode ended, not the
    new episode's) and the done flag that stops bootstrapping (termination only: a truncation
    (t_max, or a neighbour's crash) bootstraps)."""
    nxt = env_obs_next.copy()
    if final is not None:
        nxt[final[0]] = final[1][final[0]]
    return nxt, term.astype(np.float32)


class Clock:
    """The wall-time budget (--budget-minutes) and the checkpoint period (--checkpoint-minutes).
    SIGTERM or SIGINT ends the budget early: the trainer finishes its update, writes its checkpoint
    and actor, and exits, so a run stopped by hand (or by a cluster's time limit) loses nothing."""

    def __init__(self, args):
        self.start = self.last = time.time()
        self.budget_s, self.period_s = 60 * args.budget_minutes, 60 * args.checkpoint_minutes
        self.stopped = False
        for sig in (signal.SIGTERM, signal.SIGINT):
            signal.signal(sig, self._stop)

    def _stop(self, signum, frame) -> None:
        print(f"{signal.Signals(signum).name}: stopping after this update", flush=True)
        self.stopped = True

    def out_of_time(self) -> bool:
        return self.stopped or (bool(self.budget_s) and time.time() - self.start > self.budget_s)

    def checkpoint_due(self) -> bool:
        if time.time() - self.last <= self.period_s:
            return False
        self.last = time.time()
        return True


def add_off_policy_args(p) -> None:
    """The replay and update settings SAC and DDPG share (OffPolicyRun.loop reads them)."""
    p.add_argument("--buffer-size", type=int, default=200_000, help="transitions (agent-steps) kept")
    p.add_argument("--batch-size", type=int, default=256)
    p.add_argument("--learning-starts", type=int, default=10_000, help="agent-steps of uniform actions first")
    p.add_argument("--updates-per-step", type=int, default=1,
                   help="gradient steps per lockstep tick (E * N agent-steps; 256 samples per 40 new ones at E=8)")
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--tau", type=float, default=0.005)
    p.add_argument("--reward-scale", type=float, default=1.0, help="rewards are multiplied by this for learning")
    p.add_argument("--hidden", type=int, nargs="+", default=[128, 128],
                   help="CleanRL uses 256 256; 128 128 keeps updates near the engine's collection rate on one core")
    p.add_argument("--report-steps", type=int, default=10_000)
    p.add_argument("--average-horizon", type=int, default=100_000,
                   help="agent-steps: also export OUT/average.bin, an exponential moving average of the "
                        "actor's weights over about this many agent-steps (0: off); training never reads it")


class AveragedActor:
    """An exponential moving average of the actor's weights (Polyak averaging of the iterates),
    exported beside the actor. Successive DDPG and SAC actors a few minutes apart flew anywhere
    from 0 to 7 of 8 selection episodes; an average over nearby iterates may be steadier, and
    keeping it costs training nothing."""

    def __init__(self, net: nn.Sequential, horizon: int, agents_per_tick: int):
        self.net = copy.deepcopy(net)
        self.rate = min(1.0, agents_per_tick / horizon)  # one update per lockstep tick of B agent-steps

    def update(self, net: nn.Sequential) -> None:
        with torch.no_grad():
            for avg, p in zip(self.net.parameters(), net.parameters()):
                avg.lerp_(p, self.rate)


class OffPolicyRun:
    """What SAC and DDPG keep beside their networks: the feature normaliser, the replay buffer, the
    counters ("agent_steps", "grad_steps") and the learning curve, restored from the run's
    checkpoint when there is one; save() writes it back with every network, optimiser and tensor
    of `modules` and every RNG state, and exports the actor."""

    def __init__(self, args, run: Run, modules: dict, rng: np.random.Generator, algorithm: str):
        self.args, self.run, self.modules, self.rng, self.algorithm = args, run, modules, rng, algorithm
        self.obs_norm = FeatureNormalizer(run.env.F)
        self.replay = Replay(args.buffer_size, run.env.F)
        self.counters = {"agent_steps": 0, "grad_steps": 0}
        if run.ckpt:
            self._restore(run.ckpt)
            print(f"resumed {run.ckpt_path} at {self.counters['agent_steps']} agent-steps", flush=True)
        self.progress = Progress(args.out, resume_steps=self.counters["agent_steps"] if run.ckpt else None)

    def _restore(self, ckpt: dict) -> None:
        for k, v in self.modules.items():
            if isinstance(v, torch.Tensor):
                with torch.no_grad():
                    v.copy_(ckpt["modules"][k])
            else:
                v.load_state_dict(ckpt["modules"][k])
        self.obs_norm.rms.load(ckpt["obs_rms"])
        self.replay.load(ckpt["replay"])
        set_rng_state(ckpt["rng"])
        self.rng.bit_generator.state = ckpt["np_rng"]
        self.counters = {"agent_steps": ckpt["agent_steps"], "grad_steps": ckpt["grad_steps"]}

    def save(self, actor_net: nn.Sequential, average: AveragedActor | None) -> None:
        state = {k: (v.detach().clone() if isinstance(v, torch.Tensor) else v.state_dict())
                 for k, v in self.modules.items()}
        save_checkpoint(self.run.ckpt_path, {
            "modules": state, "obs_rms": self.obs_norm.rms.state(), "replay": self.replay.state(), **self.counters,
            "rng": rng_state(), "np_rng": self.rng.bit_generator.state,
            "episodes_started": self.run.env.episodes_started, "args": vars(self.args), "stages": self.run.stages,
            "actor_average": average.net.state_dict() if average else None})
        export_actors(self.args, self.counters["agent_steps"], self.run.env, self.algorithm, "relu", actor_net,
                      self.obs_norm)
        if average:
            export_actors(self.args, self.counters["agent_steps"], self.run.env, self.algorithm, "relu",
                          average.net, self.obs_norm, name="average")

    def _average(self, actor_net: nn.Sequential) -> AveragedActor | None:
        """The averaged actor, restored from the checkpoint (a checkpoint written without one
        starts it from the current actor)."""
        if not self.args.average_horizon:
            return None
        average = AveragedActor(actor_net, self.args.average_horizon, self.run.env.B)
        saved = self.run.ckpt.get("actor_average") if self.run.ckpt else None
        if saved:
            average.net.load_state_dict(saved)
        return average

    def loop(self, explore, update, actor_net, status) -> None:
        """The collection loop: uniform actions for the first args.learning_starts agent-steps,
        then explore(normalised features) -> actions in [-1, 1]; every tick stores the B
        transitions and, once learning, runs args.updates_per_step update() calls; actor_net()
        is the network to export (and, with --average-horizon, to average), status() adds to the
        progress line."""
        args, env, counters = self.args, self.run.env, self.counters
        average = self._average(actor_net())
        clock = Clock(args)
        next_report = counters["agent_steps"] + args.report_steps
        collect_s = update_s = 0.0
        n_collect = n_update = 0
        while counters["agent_steps"] < args.budget_steps and not clock.out_of_time():
            t0 = time.time()
            obs = env.obs
            if counters["agent_steps"] < args.learning_starts:
                act = self.rng.uniform(-1, 1, (env.B, 3)).astype(np.float32)
            else:
                with torch.no_grad():
                    act = explore(torch.from_numpy(self.obs_norm(obs)))
            self.obs_norm.rms.update(obs)
            nxt, reward, term, trunc, final, episodes = env.step(act)
            stored_next, done = transition_targets(nxt, final, term)
            self.replay.add(obs, act, reward, stored_next, done)
            self.progress.add(episodes)
            counters["agent_steps"] += env.B
            collect_s += time.time() - t0
            n_collect += env.B
            if counters["agent_steps"] >= args.learning_starts:
                t0 = time.time()
                for _ in range(args.updates_per_step):
                    update()
                    counters["grad_steps"] += 1
                if average:
                    average.update(actor_net())
                update_s += time.time() - t0
                n_update += args.updates_per_step * args.batch_size
            if counters["agent_steps"] >= next_report:
                next_report += args.report_steps
                self.progress.report(counters["agent_steps"],
                                     f"{status()}collect {n_collect / max(collect_s, 1e-9):.0f}/s  "
                                     f"update {n_update / max(update_s, 1e-9):.0f} samples/s")
                collect_s = update_s = 0.0
                n_collect = n_update = 0
            if clock.checkpoint_due():
                self.save(actor_net(), average)
        self.save(actor_net(), average)
        print(f"wrote {os.path.join(args.out, 'actor.bin')}", flush=True)
