"""swarmsim from Python: the batched, deterministic drone-swarm engine in the Gymnasium 1.x shape.

    import swarmsim
    exp = swarmsim.Experiment("experiments/street.yaml", overrides={"sim.t_max": 20})
    env = swarmsim.VecEnv(exp, num_envs=8, seed=0, observations=["state", "direction"])
    obs, info = env.reset()
    flock = swarmsim.policy("flocking", exp)
    obs, reward, terminated, truncated, info = env.step(env.act(flock))

Arrays are per agent: (num_envs, agents, ...). See python/README.md.
"""

from __future__ import annotations

import numpy as np

from . import _core
from ._core import Experiment, Policy, combine_digests

__all__ = ["Experiment", "Policy", "VecEnv", "policy", "evaluate", "combine_digests"]

try:  # real spaces when gymnasium is importable; plain descriptions otherwise
    import gymnasium as _gym
except ImportError:  # pragma: no cover - gymnasium is not a Debian package
    _gym = None


def policy(spec: str, experiment: Experiment) -> Policy:
    """A built-in C++ policy: "goal", "flocking", "expert", "student:WEIGHTS" or "rl:ACTOR"."""
    return _core.policy(spec, experiment)


def _box(low, high, shape, dtype):
    if _gym is not None:
        return _gym.spaces.Box(low=low, high=high, shape=shape, dtype=dtype)
    return {"low": low, "high": high, "shape": shape, "dtype": np.dtype(dtype)}


class VecEnv:
    """`num_envs` episodes of N drones stepped in lockstep by the C++ engine.

    Autoreset is Gymnasium's same-step mode: an env whose episode ended in `step` is reset
    inside that call, its observation is already the new episode's, and the terminal
    observation is in info["final_obs"] (rows where info["_final_obs"] is True).
    Observations are views of the env's buffers: they stay valid until the next reset() or
    step(), which overwrite them in place (copy them to keep them).
    """

    metadata = {"autoreset_mode": _gym.vector.AutoresetMode.SAME_STEP if _gym is not None
                and hasattr(_gym.vector, "AutoresetMode") else "SameStep"}

    def __init__(self, experiment: Experiment, num_envs: int = 1, seed: int = 0, threads: int = 0,
                 observations=("detections", "depth", "imu", "direction"), features=None):
        self.experiment = experiment
        layout = "" if not features else "{" + ", ".join(f"{k}: {v}" for k, v in features.items()) + "}"
        self._env = _core.VecEnv(experiment, int(num_envs), int(seed), int(threads), list(observations), layout)
        self.feature_layout = self._env.feature_layout  # YAML of the "features" observation's layout
        self.num_envs = self._env.num_envs
        self.num_agents = self._env.num_agents
        self.observation_names = tuple(observations)
        self.single_action_space = _box(-experiment.v_max, experiment.v_max, (self.num_agents, 3), np.float64)
        self.single_observation_space = self._spaces(self._env.observations())

    def _spaces(self, obs):
        out = {}
        for name, a in obs.items():
            if name == "state":
                out[name] = {k: _box(-np.inf, np.inf, v.shape[1:], v.dtype) for k, v in a.items()}
            elif name == "gray":
                out[name] = _box(0, 255, a.shape[1:], a.dtype)
            elif name in ("detections", "direction"):
                out[name] = _box(-1.0 if name == "direction" else 0.0, 1.0, a.shape[1:], a.dtype)
            elif name == "detection_count":
                out[name] = _box(0, obs["detections"].shape[2], a.shape[1:], a.dtype)
            else:
                out[name] = _box(-np.inf, np.inf, a.shape[1:], a.dtype)
        if _gym is not None:
            return _gym.spaces.Dict({k: _gym.spaces.Dict(v) if isinstance(v, dict) else v for k, v in out.items()})
        return out

    def reset(self, seed: int | None = None, options=None):
        self._env.reset(seed)
        return self._env.observations(), {"episode_seed": np.array(self._env.episode_seeds)}

    def step(self, actions):
        actions = np.asarray(actions, dtype=np.float64)
        if actions.shape != (self.num_envs, self.num_agents, 3):
            raise ValueError(f"actions: expected shape ({self.num_envs}, {self.num_agents}, 3), got {actions.shape}")
        self._env.step(actions)
        reward, terms = self._env.rewards()
        terminated, truncated, ended = self._env.flags()
        info = {"reward_terms": terms, "episode_seed": np.array(self._env.episode_seeds)}
        if ended.any():
            info["final_obs"] = self._env.final_observations()
            info["_final_obs"] = ended
        return self._env.observations(), reward, terminated, truncated, info

    def scene(self, env: int) -> str:
        """The scene env `env`'s current episode flies, as YAML: its own draw when the scene is
        drawn per episode (what `swarmsim run` writes as scene_<seed>.yaml), else the experiment's."""
        return self._env.scene(int(env))

    def waypoints(self, env: int):
        """The migration points of env `env`'s current episode (Experiment.waypoints is the
        scene file's, which a scene drawn per episode moves)."""
        return self._env.waypoints(int(env))

    def act(self, policy: Policy):
        """The actions (num_envs, agents, 3) a built-in policy chooses for the current observations."""
        return self._env.act(policy)

    def expert_actions(self):
        """The privileged NMPC expert's command for every agent at the current state (num_envs, agents, 3)."""
        return self._env.expert_actions()

    def metrics(self):
        """What metrics.json holds for the episodes finished so far."""
        return self._env.metrics()

    def digest(self):
        """{episode seed: digest} of the episodes finished so far (as `swarmsim digest` prints them)."""
        return self._env.digests()

    def close(self):
        pass


def evaluate(experiment: Experiment, policy, episodes: int = 20, out: str | None = None, num_envs: int = 8,
             observations=("detections", "depth", "imu", "direction"), yes: bool = False):
    """Runs `episodes` episodes (seeds experiment.seed + k) and writes config.yaml, metrics.json
    and digest.txt into `out` as the CLI does. `policy` is a spec string, a Policy, or a Python
    callable obs -> actions (num_envs, agents, 3), recorded in config.yaml as "python:NAME" (such a
    folder is for `swarmsim collect`; the CLI cannot rerun it). Returns the metrics.json content.
    Like the CLI, refuses a run whose memory exceeds the machine's, and one of more than a week
    unless `yes`."""
    if out is None:
        raise ValueError("evaluate: out is required (the folder metrics.json goes to)")
    label = policy if isinstance(policy, str) else getattr(policy, "name", None)
    if isinstance(policy, str):
        policy = _core.policy(policy, experiment)
    if isinstance(policy, Policy):
        return _core.evaluate_native(experiment, policy, label, int(episodes), str(out), bool(yes))
    if not callable(policy):
        raise ValueError("evaluate: policy must be a spec string, a swarmsim.Policy or a callable obs -> actions")
    env = VecEnv(experiment, num_envs=min(num_envs, episodes), seed=experiment.seed, observations=observations)
    obs, _ = env.reset()
    wanted = set(range(experiment.seed, experiment.seed + episodes))
    while not wanted.issubset(env.digest().keys()):
        obs, *_ = env.step(policy(obs))
    return env._env.write_results(experiment, "python:" + getattr(policy, "__name__", type(policy).__name__),
                                  int(episodes), str(out))
