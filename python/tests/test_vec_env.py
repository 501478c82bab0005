"""swarmsim.VecEnv against the CLI: digests, observations, autoreset, rewards, bad input."""
import json
import os
import subprocess

import numpy as np
import pytest

import swarmsim

SRC = os.environ["SWARMSIM_SOURCE_DIR"]
CLI = os.environ["SWARMSIM_CLI"]
STREET = os.path.join(SRC, "experiments", "street.yaml")
FOREST = os.path.join(SRC, "experiments", "forest.yaml")
SMALL_FRAMES = {"sensors.gray.width": 96, "sensors.gray.height": 48, "sensors.depth.width": 32,
                "sensors.depth.height": 32}


def cli(*args):
    return subprocess.run([CLI, *args], check=True, capture_output=True, text=True).stdout.strip()


def fly(env, policy, episodes):
    env.reset()
    while len(env.digest()) < episodes:
        env.step(env.act(policy))
    return env.digest()


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("num_envs", [1, 3])
def test_flocking_digests_equal_the_cli(threads, num_envs):
    exp = swarmsim.Experiment(STREET, overrides={"sim.t_max": 3})
    env = swarmsim.VecEnv(exp, num_envs=num_envs, seed=5, threads=threads, observations=["state"])
    got = fly(env, swarmsim.policy("flocking", exp), 4)
    want = cli("digest", STREET, "--set", "sim.t_max=3", "--seed", "5", "--episodes", "4", "--policy", "flocking")
    assert swarmsim.combine_digests([got[s] for s in range(5, 9)]) == want


def test_scenes_drawn_per_episode_give_the_cli_digests():
    # Autoreset draws each new episode's forest from its seed, as `swarmsim digest` does.
    overrides = {"scene": "../scenes/forest_random.yaml", "sim.t_max": 2}
    exp = swarmsim.Experiment(FOREST, overrides=overrides)
    env = swarmsim.VecEnv(exp, num_envs=2, seed=7, observations=["state"])
    got = fly(env, swarmsim.policy("goal", exp), 3)
    want = cli("digest", FOREST, "--set", "scene=../scenes/forest_random.yaml", "--set", "sim.t_max=2", "--seed", "7",
               "--episodes", "3", "--policy", "goal")
    assert swarmsim.combine_digests([got[s] for s in range(7, 10)]) == want
    fixed = cli("digest", FOREST, "--set", "sim.t_max=2", "--seed", "7", "--episodes", "3", "--policy", "goal")
    assert want != fixed


def test_each_env_reports_the_scene_its_episode_draws(tmp_path):
    # Drawn streets put the turn and its waypoints elsewhere per episode; env.scene(e) is the
    # scene_<seed>.yaml the CLI writes, and the direction observation points at env.waypoints(e).
    overrides = {"scene": "../scenes/street_random.yaml", "scene.random_street.turn": "either", "sim.t_max": 0.2}
    exp = swarmsim.Experiment(STREET, overrides=overrides)
    env = swarmsim.VecEnv(exp, num_envs=3, seed=11, observations=["state", "direction"])
    obs, _ = env.reset()
    cli("run", STREET, *[a for k, v in overrides.items() for a in ("--set", f"{k}={v}")], "--seed", "11",
        "--episodes", "3", "--policy", "goal", "--out", str(tmp_path))
    for e in range(3):
        assert env.scene(e) == (tmp_path / f"scene_{11 + e}.yaml").read_text()
        to = np.array(env.waypoints(e)[0]) - obs["state"]["position"][e]
        np.testing.assert_allclose(obs["direction"][e], to / np.linalg.norm(to, axis=-1, keepdims=True), atol=1e-6)
    assert len({str(env.waypoints(e)) for e in range(3)}) == 3
    assert env.waypoints(0) != exp.waypoints
    with pytest.raises(ValueError, match="env: must be in"):
        env.scene(3)


def test_observations_have_their_shapes_dtypes_and_content():
    exp = swarmsim.Experiment(FOREST)
    env = swarmsim.VecEnv(exp, num_envs=2, seed=0,
                          observations=["gray", "depth", "detections", "imu", "direction", "state"])
    obs, info = env.reset()
    E, N = 2, 5
    assert obs["gray"].shape == (E, N, 360, 720) and obs["gray"].dtype == np.uint8
    assert obs["depth"].shape == (E, N, 224, 224) and obs["depth"].dtype == np.float32
    assert obs["detections"].shape == (E, N, 8, 4) and obs["detections"].dtype == np.float32
    assert obs["detection_count"].shape == (E, N) and obs["detection_count"].dtype == np.int32
    assert obs["imu"].shape == (E, N, 18) and obs["direction"].shape == (E, N, 3)
    assert list(info["episode_seed"]) == [0, 1]
    # The boxes `swarmsim render` writes for agent 0 of episode 0 at the start, exactly.
    out = os.path.join(os.environ.get("TMPDIR", "/tmp"), "swarmsim_py_render")
    cli("render", FOREST, "--step", "0", "--agent", "0", "--out", out)
    boxes = json.load(open(os.path.join(out, "boxes.json")))["detections"]
    assert obs["detection_count"][0, 0] == len(boxes) > 0
    for k, b in enumerate(boxes):
        assert obs["detections"][0, 0, k].tolist() == [np.float32(b[key]) for key in ("x", "y", "size_x", "size_y")]
    # The direction is the unit vector to the first waypoint; the IMU ends with it and starts with v.
    p, v = obs["state"]["position"], obs["state"]["velocity"]
    to = np.array(exp.waypoints[0]) - p
    np.testing.assert_allclose(obs["direction"], to / np.linalg.norm(to, axis=-1, keepdims=True), atol=1e-6)
    np.testing.assert_allclose(obs["imu"][..., 15:], obs["direction"], atol=1e-7)
    np.testing.assert_allclose(obs["imu"][..., :3], v, atol=1e-7)
    assert 0.5 < obs["depth"].min() and obs["depth"].max() <= 20.0
    # The frames are the engine's own buffers: the next step renders into the same memory.
    before = obs["depth"].copy()
    after, *_ = env.step(env.act(swarmsim.policy("goal", exp)))
    for name in ("gray", "depth", "detections", "imu"):
        assert np.shares_memory(after[name], obs[name]), name
    assert not np.array_equal(obs["depth"], before)


def test_gray_observation_is_the_whole_frame_and_detections_match_without_it():
    exp = swarmsim.Experiment(FOREST, overrides={"sim.t_max": 1})
    whole = swarmsim.VecEnv(exp, num_envs=1, seed=3, observations=["gray", "detections"])
    boxes = swarmsim.VecEnv(exp, num_envs=1, seed=3, observations=["detections"])
    goal = swarmsim.policy("goal", exp)
    a, b = whole.reset()[0], boxes.reset()[0]
    assert b["detection_count"].sum() > 0
    for _ in range(5):
        # The gray frame asked for is whole: ground, trees and sky, not only the drones' tiles.
        assert len(np.unique(a["gray"][0, 0])) > 3
        assert np.array_equal(a["detections"], b["detections"])
        assert np.array_equal(a["detection_count"], b["detection_count"])
        a, b = whole.step(whole.act(goal))[0], boxes.step(boxes.act(goal))[0]


def test_views_are_stable_until_the_next_step_which_overwrites_them():
    exp = swarmsim.Experiment(STREET)
    env = swarmsim.VecEnv(exp, num_envs=2, observations=["state"])
    obs, _ = env.reset()
    before = obs["state"]["position"].copy()
    flock = swarmsim.policy("flocking", exp)
    actions = env.act(flock)
    env.expert_actions()
    np.testing.assert_array_equal(obs["state"]["position"], before)  # acting reads, never writes
    after, *_ = env.step(actions)
    assert np.shares_memory(after["state"]["position"], obs["state"]["position"])
    assert not np.array_equal(obs["state"]["position"], before)


def test_same_step_autoreset():
    exp = swarmsim.Experiment(STREET, overrides={"sim.t_max": 0.5})
    env = swarmsim.VecEnv(exp, num_envs=2, seed=10, observations=["state"])
    obs, _ = env.reset()
    start = obs["state"]["position"].copy()
    flock = swarmsim.policy("flocking", exp)
    for tick in range(5):
        obs, reward, terminated, truncated, info = env.step(env.act(flock))
        assert truncated.all() == (tick == 4) and not terminated.any()
    assert getattr(env.metadata["autoreset_mode"], "value", env.metadata["autoreset_mode"]) == "SameStep"
    assert info["_final_obs"].all() and list(info["episode_seed"]) == [12, 13]
    final = info["final_obs"]["state"]["position"]
    assert np.linalg.norm(final - start, axis=-1).min() > 0.1  # the terminal state moved away
    # The new episodes start where seeds 12 and 13 start.
    fresh = swarmsim.VecEnv(exp, num_envs=2, seed=12, observations=["state"]).reset()[0]["state"]["position"]
    np.testing.assert_array_equal(obs["state"]["position"], fresh)
    assert sorted(env.digest()) == [10, 11]


def test_a_crash_terminates_the_crashing_agent_and_truncates_the_survivors():
    exp = swarmsim.Experiment(STREET)
    env = swarmsim.VecEnv(exp, num_envs=1, observations=["state"])
    env.reset()
    dive = np.zeros((1, env.num_agents, 3))
    dive[0, 0, 2] = -exp.v_max  # agent 0 flies into the ground, the rest hover
    for tick in range(100):
        _, reward, terminated, truncated, info = env.step(dive)
        if info.get("_final_obs", np.zeros(1, bool)).any():
            break
        assert not terminated.any() and not truncated.any()
    else:
        pytest.fail("the diving drone did not crash within 10 s")
    assert env.metrics()["episodes"][0]["crash_log"][0]["hit"] == "ground"
    assert terminated[0].tolist() == [True] + [False] * (env.num_agents - 1)
    assert truncated[0].tolist() == [False] + [True] * (env.num_agents - 1)
    assert info["reward_terms"]["crash"][0, 0] < 0 and (info["reward_terms"]["crash"][0, 1:] == 0).all()


def test_rewards_are_the_sum_of_their_terms():
    exp = swarmsim.Experiment(STREET)
    env = swarmsim.VecEnv(exp, num_envs=2, observations=["state"])
    env.reset()
    _, reward, *_, info = env.step(env.expert_actions())
    terms = info["reward_terms"]
    assert set(terms) == {"separation", "migration", "control", "clearance", "crash", "waypoint"}
    np.testing.assert_allclose(reward, sum(terms.values()), rtol=1e-12)
    assert (terms["migration"] < 0).all() and (terms["control"] <= 0).all()


def test_evaluate_writes_what_collect_reads(tmp_path):
    exp = swarmsim.Experiment(STREET, overrides={"sim.t_max": 2})
    native = swarmsim.evaluate(exp, "flocking", episodes=3, out=str(tmp_path / "native"))
    assert native["summary"]["episodes"] == 3
    assert (tmp_path / "native" / "digest.txt").read_text().strip() == cli(
        "digest", STREET, "--set", "sim.t_max=2", "--episodes", "3", "--policy", "flocking")
    def ahead(obs):
        return np.tile([1.0, 0.0, 0.0], obs["state"]["position"].shape[:2] + (1,))

    got = swarmsim.evaluate(exp, ahead, episodes=3, out=str(tmp_path / "callable"), num_envs=2,
                            observations=["state"])
    assert [e["seed"] for e in got["episodes"]] == [0, 1, 2]
    table = cli("collect", str(tmp_path / "native"), str(tmp_path / "callable"))
    assert "| street | flocking |" in table and "| street | python:ahead |" in table


def test_bad_input_raises_value_error_with_the_cli_message(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"scene: {SRC}/scenes/street.yaml\nsim: {{t_maxx: 3}}\n")
    with pytest.raises(ValueError, match=r"bad.yaml.*sim.t_maxx"):
        swarmsim.Experiment(str(bad))
    with pytest.raises(ValueError, match="cannot open"):
        swarmsim.Experiment(str(tmp_path / "missing.yaml"))
    with pytest.raises(ValueError, match="sim.t_max"):
        swarmsim.Experiment(STREET, overrides={"sim.t_max": -1})
    exp = swarmsim.Experiment(STREET)
    with pytest.raises(ValueError, match="observations"):
        swarmsim.VecEnv(exp, observations=["lidar"])
    env = swarmsim.VecEnv(exp, num_envs=2, observations=["state"])
    env.reset()
    with pytest.raises(ValueError, match="actions"):
        env.step(np.zeros((2, 4, 3)))
    with pytest.raises(ValueError, match="reads frames"):
        env.act(swarmsim.policy("student:" + os.path.join(SRC, "policies/models/street.weights"), exp))
    sizes = swarmsim.Experiment(STREET, overrides={"scene.per_episode": "true", "scene.random_starts.enabled": "true",
                                                   "scene.random_starts.count": "[3, 6]"})
    with pytest.raises(ValueError, match=r"random_starts.count': VecEnv steps one swarm size"):
        swarmsim.VecEnv(sizes, observations=["state"])


def test_a_nan_action_raises_naming_the_episode_agent_and_tick():
    exp = swarmsim.Experiment(STREET, overrides={"sim.t_max": 3})
    env = swarmsim.VecEnv(exp, num_envs=2, seed=5, observations=["state"])
    env.reset()
    actions = np.zeros((2, env.num_agents, 3))
    env.step(actions)
    actions[1, 3, 0] = np.nan
    with pytest.raises(RuntimeError, match=r"episode seed 6, agent 3, tick 1 .*non-finite velocity"):
        env.step(actions)


def test_absurd_requests_are_refused_up_front_as_the_cli_refuses_them(tmp_path):
    huge = swarmsim.Experiment(STREET, overrides={"sensors.gray.width": 4096, "sensors.gray.height": 4096})
    with pytest.raises(ValueError, match=r"this needs \d+ GiB of memory .*4096 environments.*the machine has"):
        swarmsim.VecEnv(huge, num_envs=4096, observations=["gray"])
    with pytest.raises(ValueError, match=r"at least \d+ days.*yes"):
        long = swarmsim.Experiment(STREET, overrides={"sim.t_max": 1e5, "trajectories": False})
        swarmsim.evaluate(long, "goal", episodes=100000, out=str(tmp_path / "years"))
    assert not (tmp_path / "years").exists()
