"""The RL baselines (policies/rl/): the features observation, the C++ actor against PyTorch on
recorded observations, and each trainer end to end at a few hundred agent-steps with resume."""
import csv
import json
import os
import subprocess
import sys

import numpy as np
import pytest
import torch

import swarmsim

SRC = os.environ["SWARMSIM_SOURCE_DIR"]
CLI = os.environ["SWARMSIM_CLI"]
STREET = os.path.join(SRC, "experiments", "street.yaml")
SMALL = {"sensors.gray.width": 96, "sensors.gray.height": 48, "sensors.depth.width": 32,
         "sensors.depth.height": 32, "sim.t_max": 2}
SMALL_SET = [f"{k}={v}" for k, v in SMALL.items()]
SMALL_ARGS = [a for s in SMALL_SET for a in ("--set", s)]
sys.path.insert(0, os.path.join(SRC, "policies", "rl"))
import common  # noqa: E402
import ddpg  # noqa: E402
import imitate  # noqa: E402
import ppo  # noqa: E402
import sac  # noqa: E402
import selection  # noqa: E402


def test_features_observation_is_the_encoders_vector():
    exp = swarmsim.Experiment(STREET, overrides=SMALL)
    env = swarmsim.VecEnv(exp, num_envs=2, seed=3, observations=["features", "imu", "detections"])
    obs, _ = env.reset()
    assert obs["features"].shape == (2, 5, 18 + 4 * 6 + 64) and obs["features"].dtype == np.float32
    np.testing.assert_array_equal(obs["features"][..., :18], obs["imu"])
    flags = obs["features"][..., 18:42].reshape(2, 5, 4, 6)[..., 5]
    np.testing.assert_array_equal(flags.sum(-1), np.minimum(obs["detection_count"], 4))
    small = swarmsim.VecEnv(exp, num_envs=1, observations=["features"], features={"depth_height": 2, "boxes": 1})
    assert small.reset()[0]["features"].shape == (1, 5, 18 + 6 + 2 * 8)
    with pytest.raises(ValueError, match="boxes"):
        swarmsim.VecEnv(exp, observations=["features"], features={"boxes": -1})
    # The altitude (as student.altitude_input) follows the IMU vector.
    alt = swarmsim.VecEnv(exp, num_envs=2, seed=3, observations=["features", "state"], features={"altitude": "true"})
    obs, _ = alt.reset()
    assert obs["features"].shape == (2, 5, 18 + 1 + 4 * 6 + 64)
    np.testing.assert_allclose(obs["features"][..., 18], obs["state"]["position"][..., 2], rtol=1e-6)
    np.testing.assert_array_equal(obs["features"][..., 19:], env.reset()[0]["features"][..., 18:])


def random_actor(tmp_path, activation):
    """An exported actor with random weights and feature statistics from a few real ticks."""
    env = common.SwarmEnv(STREET, 2, 0, SMALL)
    norm = common.FeatureNormalizer(env.F)
    for _ in range(5):
        norm(env.obs, update=True)
        env.step(np.random.default_rng(0).uniform(-1, 1, (env.B, 3)))
    torch.manual_seed(0)
    net = common.mlp([env.F, 32, 32, 3], activation, last_std=1.0)
    path = str(tmp_path / f"actor_{activation}.bin")
    common.export_actor(path, env, "test", activation, net, norm)
    return path, net, norm


@pytest.mark.parametrize("activation", ["tanh", "relu"])
def test_cpp_actor_equals_pytorch_on_recorded_observations(tmp_path, activation):
    path, net, norm = random_actor(tmp_path, activation)
    exp = swarmsim.Experiment(STREET, overrides=SMALL)
    cpp = swarmsim.policy("rl:" + path, exp)
    ref = common.TorchActor(path)
    env = swarmsim.VecEnv(exp, num_envs=3, seed=7, observations=["features"])
    obs, _ = env.reset()
    worst = 0.0
    for _ in range(30):  # through an autoreset (t_max 2 s)
        features = obs["features"].copy()
        a = env.act(cpp)
        want = ref(features.reshape(-1, features.shape[-1])).reshape(a.shape)
        worst = max(worst, float(np.abs(a - want).max()))
        with torch.no_grad():  # the float32 training network, as trained
            train = exp.v_max * torch.tanh(net(torch.from_numpy(norm(features.reshape(-1, features.shape[-1])))))
        np.testing.assert_allclose(a.reshape(-1, 3), train.numpy(), atol=1e-5)
        obs, *_ = env.step(a)
    assert worst < 1e-6, worst
    assert len(env.digest()) >= 3


def test_refuses_bad_actor_files(tmp_path):
    path, _, _ = random_actor(tmp_path, "tanh")
    exp = swarmsim.Experiment(STREET, overrides=SMALL)
    b = bytearray(open(path, "rb").read())
    b[len(b) // 2] ^= 1
    bad = tmp_path / "bad.bin"
    bad.write_bytes(bytes(b))
    with pytest.raises(ValueError, match="checksum mismatch"):
        swarmsim.policy(f"rl:{bad}", exp)
    r = subprocess.run([CLI, "eval", STREET, "--policy", f"rl:{bad}", "--episodes", "1", "--out", str(tmp_path / "e")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and str(bad) in r.stderr and "checksum mismatch" in r.stderr
    other = swarmsim.Experiment(STREET, overrides={**SMALL, "sensors.max_range": 10})
    with pytest.raises(ValueError, match="RL actor"):
        swarmsim.policy("rl:" + path, other)


def rows(out):
    with open(os.path.join(out, "curve.csv")) as f:
        return list(csv.DictReader(f))


TRAINERS = {
    "ppo": (ppo, ["--num-steps", "20", "--minibatches", "2", "--update-epochs", "2", "--hidden", "16"], 100, 300),
    "sac": (sac, ["--learning-starts", "100", "--batch-size", "32", "--report-steps", "100", "--hidden", "16"], 200, 400),
    "ddpg": (ddpg, ["--learning-starts", "100", "--batch-size", "32", "--report-steps", "100", "--hidden", "16"], 200, 400),
    "td3": (ddpg, ["--td3", "1", "--learning-starts", "100", "--batch-size", "32", "--report-steps", "100",
                   "--hidden", "16"], 200, 400),
}


def trainer_args(name, out):
    """A trainer's command line on the small street: seed 3, one episode at a time, its small settings."""
    return ["--exp", STREET, "--seed", "3", "--out", str(out), "--num-envs", "1", *SMALL_ARGS, *TRAINERS[name][1]]


@pytest.mark.parametrize("name", list(TRAINERS))
def test_trainer_end_to_end_with_resume(tmp_path, name):
    module, _, first, total = TRAINERS[name]
    out = str(tmp_path / name)
    base = trainer_args(name, out)
    module.main(base + ["--budget-steps", str(first)])
    ckpt = common.load_checkpoint(os.path.join(out, "checkpoint.pt"))
    assert ckpt["agent_steps"] >= first
    module.main(base + ["--budget-steps", str(total), "--resume"])
    again = common.load_checkpoint(os.path.join(out, "checkpoint.pt"))
    assert again["agent_steps"] >= total > ckpt["agent_steps"]
    assert again["episodes_started"] > ckpt["episodes_started"]  # resumed runs fly fresh seeds
    steps = [int(r["agent_steps"]) for r in rows(out)]
    assert steps == sorted(steps) and steps[-1] >= total - 100
    episodes = [int(r["episodes"]) for r in rows(out)]
    assert episodes == sorted(episodes) and episodes[-1] > 0
    actor = os.path.join(out, "actor.bin")
    names = ["actor"] if name == "ppo" else ["actor", "average"]  # the off-policy trainers also average
    kept = {f"{n}_{c['agent_steps']}.bin" for n in names for c in (ckpt, again)}
    assert set(os.listdir(os.path.join(out, "actors"))) == kept  # one per checkpoint, for selection
    with open(actor, "rb") as a, open(os.path.join(out, "actors", f"actor_{again['agent_steps']}.bin"), "rb") as b:
        assert a.read() == b.read()
    r = subprocess.run([CLI, "eval", STREET, "--policy", "rl:" + actor, "--episodes", "1", "--out",
                        str(tmp_path / "eval"), *SMALL_ARGS],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert os.path.exists(tmp_path / "eval" / "metrics.json")


def read(path):
    with open(path, "rb") as f:
        return f.read()


@pytest.mark.parametrize("name", ["sac", "ddpg"])
def test_averaged_actor_follows_the_actor_and_is_resumed(tmp_path, name):
    module, _, first, _ = TRAINERS[name]
    whole = str(tmp_path / "whole")  # a horizon of one tick: the average is the actor
    module.main(trainer_args(name, whole) + ["--budget-steps", str(first), "--average-horizon", "1"])
    assert read(os.path.join(whole, "average.bin")) == read(os.path.join(whole, "actor.bin"))
    out = str(tmp_path / "avg")
    base = trainer_args(name, out) + ["--budget-steps", str(first)]
    module.main(base)
    averaged = read(os.path.join(out, "average.bin"))
    assert averaged != read(os.path.join(out, "actor.bin"))
    module.main(base + ["--resume"])  # nothing left to train: the checkpoint's average is written back
    assert read(os.path.join(out, "average.bin")) == averaged
    assert common.TorchActor(os.path.join(out, "average.bin")).sizes == common.TorchActor(os.path.join(out, "actor.bin")).sizes


@pytest.mark.parametrize("name", list(TRAINERS))
def test_resume_refuses_a_corrupt_checkpoint_and_leaves_it(tmp_path, name):
    module, *_ = TRAINERS[name]
    out = tmp_path / name
    out.mkdir()
    junk = b"not a torch file" * 8
    (out / "checkpoint.pt").write_bytes(junk)
    with pytest.raises(SystemExit, match="checkpoint.pt: not a checkpoint"):
        module.main(trainer_args(name, out) + ["--resume", "--budget-steps", "100"])
    assert (out / "checkpoint.pt").read_bytes() == junk


def test_resume_refuses_other_features(tmp_path):
    module, _, first, _ = TRAINERS["ppo"]
    base = trainer_args("ppo", tmp_path / "ppo") + ["--budget-steps", str(first)]
    module.main(base)
    with pytest.raises(SystemExit, match="--features"):
        module.main(base + ["--resume", "--features", "altitude=true"])


@pytest.mark.parametrize("name", ["ppo", "ddpg"])
def test_a_resume_with_other_overrides_starts_a_training_stage(tmp_path, name):
    module, _, first, total = TRAINERS[name]
    out = str(tmp_path / name)
    base = trainer_args(name, out)
    module.main(base + ["--budget-steps", str(first)])
    stage_one = common.load_checkpoint(os.path.join(out, "checkpoint.pt"))["agent_steps"]
    module.main(base + ["--set", "sim.t_max=4", "--resume", "--budget-steps", str(first)])  # nothing trained: no stage
    later = base + ["--set", "sim.t_max=3", "--resume"]  # a curriculum's next scene, as a user resumes into it
    module.main(later + ["--budget-steps", str(total)])
    module.main(later + ["--budget-steps", str(total + first)])  # the same overrides: the same stage
    with open(os.path.join(out, "stages.json")) as f:
        stages = json.load(f)
    assert [s["from_agent_steps"] for s in stages] == [0, stage_one]
    assert stages[0]["set"] == SMALL_SET and stages[1]["set"] == SMALL_SET + ["sim.t_max=3"]
    assert common.load_checkpoint(os.path.join(out, "checkpoint.pt"))["stages"] == stages


def test_sigterm_stops_a_trainer_with_its_checkpoint_written(tmp_path):
    out = tmp_path / "ppo"
    cmd = [sys.executable, os.path.join(SRC, "policies", "rl", "ppo.py"), *trainer_args("ppo", out),
           "--budget-steps", "100000000"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        for line in proc.stdout:  # wait for the first update, then stop it as a user would
            if line.startswith("agent-steps"):
                break
        proc.terminate()
        _, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 0, err
    ckpt = common.load_checkpoint(str(out / "checkpoint.pt"))
    assert 0 < ckpt["agent_steps"] < 100000000 and (out / "actor.bin").exists()


def test_selection_rule_most_successes_then_latest_earliest_crash():
    rows = [{"snapshot": "a", "agent_steps": 1, "success": 6, "earliest_crash_s": 40.0},
            {"snapshot": "b", "agent_steps": 2, "success": 6, "earliest_crash_s": 48.0},
            {"snapshot": "c", "agent_steps": 3, "success": 5, "earliest_crash_s": float("inf")},
            {"snapshot": "d", "agent_steps": 4, "success": 6, "earliest_crash_s": 33.0}]
    assert selection.choose(rows)["snapshot"] == "b"
    rows.append({"snapshot": "e", "agent_steps": 5, "success": 6, "earliest_crash_s": 48.0})
    assert selection.choose(rows)["snapshot"] == "e"  # a tie goes to the later snapshot


def test_selection_flies_every_snapshot_once_and_refuses_the_reported_seeds(tmp_path, capsys):
    module, _, first, _ = TRAINERS["ddpg"]
    out = str(tmp_path / "ddpg")
    module.main(trainer_args("ddpg", out) + ["--budget-steps", str(first), "--checkpoint-minutes", "0"])
    kept = sorted(os.listdir(os.path.join(out, "actors")))
    assert len(kept) >= 4  # actor and average at two checkpoints at least
    argv = [out, "--exp", STREET, "--episodes", "1", "--seed", "500", "--finalists", "2", "--final-episodes", "3",
            "--cli", CLI, *SMALL_ARGS]
    best = selection.main(argv)
    with open(os.path.join(out, "selection.csv")) as f:
        table = list(csv.DictReader(f))
    assert sorted(r["snapshot"] + ".bin" for r in table) == kept
    finalists = [r for r in table if r["final_episodes"]]
    assert len(finalists) == 2 and all(r["final_episodes"] == "3" for r in finalists)
    assert best["snapshot"] in {r["snapshot"] for r in finalists} and best["episodes"] == 3
    assert "chosen on seeds 500-502" in capsys.readouterr().out
    assert len(os.listdir(os.path.join(out, "selection", "seeds_501-502"))) == 2  # only the finalists fly on
    flown = os.path.join(out, "selection", "seeds_500-500", kept[0][:-4], "metrics.json")
    stamp = os.stat(flown).st_mtime_ns
    selection.main(argv)  # the eval folders are the cache
    assert os.stat(flown).st_mtime_ns == stamp
    with pytest.raises(SystemExit, match="seeds 0-39 are the reported ones"):
        selection.main([out, "--exp", STREET, "--episodes", "8", "--seed", "25", "--cli", CLI, *SMALL_ARGS])


def test_imitate_fits_the_experts_labels_and_exports_every_round(tmp_path):
    env = common.SwarmEnv(STREET, 1, 3, SMALL)
    x, y, ended = imitate.fly(env, None, 1)  # the expert flies one 2 s episode: 20 ticks of 5 drones
    assert len(ended) == 1 and x.shape == (100, env.F) and y.shape == (100, 3)
    assert np.abs(y).max() <= 1.0 and np.abs(y).max() > 0.1  # the expert's commands, in action units
    norm = common.FeatureNormalizer(env.F)
    norm(x, update=True)
    net = imitate.fit(norm(x), y, [64, 64], 300)
    with torch.no_grad():
        fitted = torch.tanh(net(torch.from_numpy(norm(x)))).numpy()
    assert np.abs(fitted - y).mean() < 0.25 * np.abs(y - y.mean(0)).mean()  # it learnt the labels
    out = tmp_path / "imitate"
    imitate.main(["--exp", STREET, *SMALL_ARGS, "--seed", "3", "--num-envs", "1", "--episodes", "1",
                  "--rounds", "1", "--hidden", "16", "--out", str(out)])
    with open(out / "rounds.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["flown_by"] for r in rows] == ["expert", "mlp"]
    assert int(rows[0]["labels"]) == 100 and int(rows[1]["aggregate"]) == 100 + int(rows[1]["labels"])
    exp = swarmsim.Experiment(STREET, overrides=SMALL)
    for k in (0, 1):  # every round's fit is an actor file the engine flies
        assert swarmsim.policy(f"rl:{out / f'round_{k}.bin'}", exp).name == "rl:imitate"
