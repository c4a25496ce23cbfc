"""``python -m handover.evaluate`` on the real env (CPU): the scripted receiver end to end, and a refused checkpoint."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch
from omegaconf import DictConfig, OmegaConf
from rsl_rl.env import VecEnv
from scipy.spatial.transform import Rotation
from tensordict import TensorDict

from handover.assets import SENSOR_LINKS
from handover.assets.robots import HAND_JOINTS
from handover.kernels.task_frames import CRITIC_FIXED_COLUMNS
from handover.logging import read_metadata, read_tables
from handover.sim.config import compose_config
from handover.task.env import POLICY_OBS_DIM

CRITIC_OBS_DIM = CRITIC_FIXED_COLUMNS + len(HAND_JOINTS) + len(SENSOR_LINKS)
"""Width of the privileged ``critic`` group, as the env lays it out (68, docs/task.md)."""

REPO_DIR = Path(__file__).resolve().parents[2]
SMALL = ["sim=cpu", "episodes=4", "task.episode_length=40", "task.bank_size=64"]
"""4 worlds, 40-step episodes (all time out): the cheapest real evaluation."""


def compose_evaluate(*overrides: str) -> DictConfig:
    return compose_config(overrides, "evaluate")


SEVERAL = ["sim=cpu", "episodes=6", "max_worlds=4", "task.episode_length=40", "task.bank_size=64", "record=1"]
"""6 episodes in 4 worlds (quotas 2, 2, 1, 1), world 0 recorded."""


@pytest.fixture(scope="module")
def scripted_run(tmp_path_factory) -> tuple[Path, subprocess.CompletedProcess]:
    run_dir = tmp_path_factory.mktemp("eval") / "run"
    env = {**os.environ, "OMP_NUM_THREADS": "1", "PYTHONPATH": str(REPO_DIR)}
    result = subprocess.run([sys.executable, "-m", "handover.evaluate", "policy=scripted", *SEVERAL,
                             f"hydra.run.dir={run_dir}"], cwd=REPO_DIR, env=env, capture_output=True, text=True,
                            timeout=600)  # fmt: skip
    assert result.returncode == 0, result.stderr[-4000:]
    return run_dir, result


@pytest.mark.slow
def test_scripted_evaluation_writes_readable_results(scripted_run):
    run_dir, result = scripted_run
    assert "| total_success |" in result.stdout and "snatch_speed = 1.0" in result.stdout

    summary = json.loads((run_dir / "eval.json").read_text())
    assert summary["episodes"] == 6 and summary["config"]["worlds"] == 4
    outcomes = summary["outcomes"]
    assert sum(outcomes[name]["count"] for name in ("success", "indetermination", "fail")) == 6
    assert all(0.0 <= row["ci95_percent"][0] <= row["percent"] <= row["ci95_percent"][1] <= 100.0
               for row in outcomes.values())  # fmt: skip
    assert summary["thresholds"] == {"interpenetration_speed": 0.5, "snatch_speed": 1.0, "contact_force": 0.0,
                                     "speed_window": 0.1}  # fmt: skip
    assert summary["config"]["policy"] == "scripted" and summary["config"]["episode_length"] == 40
    # 40 steps are too short for a handover: every episode times out at its last step
    assert summary["endings"] == {"timeout": 6}
    assert "| fail | 6 | 100.0 |" in (run_dir / "eval.md").read_text()

    tables = read_tables(run_dir / "eval.mcap")
    episodes, distances = tables["episodes"], tables["distances"]
    # each world's first quota episodes: 2, 2, 1, 1
    assert list(zip(episodes["world"], episodes["episode"], strict=True)) == [(0, 0), (0, 1), (1, 0), (1, 1),
                                                                              (2, 0), (3, 0)]  # fmt: skip
    assert list(episodes["outcome"]) == ["fail"] * 6 and list(episodes["length"]) == [40] * 6
    assert (episodes["max_speed_touching_giver"] >= 0).all()
    assert ((0 <= episodes["overflow_steps"]) & (episodes["overflow_steps"] <= 3 * 40)).all()  # physics steps
    # the env's rewards summed: no grasp in 40 steps, so each is m·η·exp(-k d) + c·w_c in [-1, 1 + 8.75]
    returns = np.asarray(episodes["episode_return"])
    assert ((-40.0 <= returns) & (returns <= 40 * 9.75)).all() and (returns != 0).any()
    assert [r["episode_return"] for r in summary["episode_records"]] == pytest.approx(returns.tolist())
    # discounted by the agent's gamma: within the same per-step bounds weighted by sum(gamma^t), t < 40
    assert summary["config"]["gamma"] == pytest.approx(0.99)
    weight = (1 - 0.99**40) / (1 - 0.99)
    discounted = np.asarray(episodes["discounted_return"])
    assert ((-weight <= discounted) & (discounted <= 9.75 * weight)).all() and (discounted != returns).all()
    assert (np.asarray(episodes["grasp_step"]) == -1).all() and summary["mean_return_after_grasp_by_ending"] == {}
    # each episode's giver palm start is a draw from the TASK.md §3 box around the home palm (extrinsic XYZ
    # angles of its rotation from home), within the bank's IK tolerances; the six episodes' draws differ
    home = np.asarray(summary["config"]["giver_home_palm"])
    starts = np.asarray([r["giver_palm_start"] for r in summary["episode_records"]])
    assert starts.shape == (6, 7) and len(np.unique(starts.round(4), axis=0)) == 6
    assert (np.abs(starts[:, :3] - home[:3]) <= 0.15 + 1e-3).all()
    angles = (Rotation.from_quat(starts[:, 3:]) * Rotation.from_quat(home[3:]).inv()).as_euler("xyz")
    assert (np.abs(angles) <= np.array([0.3, 0.6, 0.3]) + 0.01).all() and np.abs(angles).max() > 0.05
    # one row per step from the reset (t = 0) to the step before each episode's end; worlds 2 and 3 stop
    # after their one episode, worlds 0 and 1 start their second at step 40
    assert list(distances["step"]) == list(range(80))
    assert [list(w) for w in distances["world"]] == [[0, 1, 2, 3]] * 40 + [[0, 1]] * 40
    assert [list(t) for t in distances["t"]] == [[t] * 4 for t in range(40)] + [[t] * 2 for t in range(40)]
    assert [list(k) for k in distances["episode"]] == [[0] * 4] * 40 + [[1] * 2] * 40
    assert all(min(d) > 0 for d in distances["hand_total"]) and all(min(d) > 0 for d in distances["target_total"])
    for column in ("grasped", "receiver_contacts", "giver_object_force"):
        assert all(len(c) == len(w) for c, w in zip(distances[column], distances["world"], strict=True)), column
    # the scripted receiver touches the object, and the giver presses on it from the first step (the
    # reset state, t = 0, has no contacts solved yet)
    assert max(max(c) for c in distances["receiver_contacts"]) > 0
    assert min(distances["giver_object_force"][1]) > 0
    assert "versions" in read_metadata(run_dir / "eval.mcap")


@pytest.mark.slow
def test_per_episode_distances_are_read_back_in_order(scripted_run):
    from handover.report import episode_distances

    series = episode_distances(scripted_run[0] / "eval.mcap", outcomes=("fail",))
    assert sorted(series) == [(0, 0), (0, 1), (1, 0), (1, 1), (2, 0), (3, 0)]
    assert all(s.shape == (40, 4) and (s[:, :3] > 0).all() for s in series.values())
    assert all((np.diff(s[:, 3]) >= 0).all() for s in series.values())  # the grasp flag is sticky
    assert episode_distances(scripted_run[0] / "eval.mcap") == {}  # no §9 success


@pytest.mark.slow
def test_recording_opens_with_every_body_animated(scripted_run):
    from pxr import Usd, UsdGeom, UsdPhysics

    path = scripted_run[0] / "recording" / "recording.usdc"
    stage = Usd.Stage.Open(str(path))
    assert stage.GetDefaultPrim().GetPath() == "/World" and UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.z
    assert (stage.GetStartTimeCode(), stage.GetEndTimeCode()) == (0, 79)  # world 0's two episodes
    assert stage.GetTimeCodesPerSecond() == pytest.approx(275 / 3)
    bodies = [p for p in Usd.PrimRange(stage.GetPrimAtPath("/World/env_0")) if p.HasAPI(UsdPhysics.RigidBodyAPI)]
    names = {str(p.GetPath()).split("/")[3] for p in bodies}
    assert names == {"giver", "receiver", "object"} and len(bodies) > 50
    assert all(UsdGeom.Xformable(p).GetTimeSamples() == list(range(80)) for p in bodies)
    assert not stage.GetPrimAtPath("/World/env_1")  # record=1
    assert list(stage.GetPrimAtPath("/World/env_0").GetCustomDataByKey("episode_outcomes")) == ["fail", "fail"]
    # the giver holds the object at the reset: its centre is near the giver palm
    obj, palm = (UsdGeom.Xformable(stage.GetPrimAtPath(f"/World/env_0/{p}")).ComputeLocalToWorldTransform(0)
                 for p in ("object", "giver/hand/palm"))  # fmt: skip
    assert (obj.ExtractTranslation() - palm.ExtractTranslation()).GetLength() < 0.15


class _ObsOnlyEnv(VecEnv):
    """Just enough of a VecEnv to build a runner (and save its untrained checkpoint) for observation groups of
    the given sizes."""

    def __init__(self, group_dims: dict[str, int]):
        self.num_envs, self.num_actions, self.max_episode_length, self.device = 2, 9, 8, "cpu"
        self.episode_length_buf = torch.zeros(2, dtype=torch.long)
        self.group_dims, self.cfg = group_dims, {}

    def get_observations(self):
        return TensorDict({name: torch.zeros(2, dim) for name, dim in self.group_dims.items()}, batch_size=[2])

    def step(self, actions):
        raise NotImplementedError


def _save_checkpoint(cfg: DictConfig, group_dims: dict[str, int], path: Path) -> None:
    from handover.runner import HandoverRunner, runner_config

    train_cfg = runner_config(OmegaConf.create({"agent": cfg.agent, "save_interval": 1}),
                              env_steps_per_iteration=16, metrics_file="unused.mcap")  # fmt: skip
    HandoverRunner(_ObsOnlyEnv(group_dims), train_cfg, None, "cpu").save(str(path))


def _write_training_config(run_dir: Path, *overrides: str) -> None:
    """The ``.hydra/config.yaml`` that ``handover.train`` with ``overrides`` would leave in ``run_dir``."""
    (run_dir / ".hydra").mkdir(parents=True)
    OmegaConf.save(compose_config(overrides, "train"), run_dir / ".hydra" / "config.yaml")


def test_differences_from_training_name_the_task_and_scene_keys_that_change_the_episodes(tmp_path):
    """Keys that change what the actor does are named with both values; training-only ones, keys the run's config
    lacks and a checkpoint without a run config give none."""
    from handover.evaluate import differences_from_training

    cfg = compose_evaluate("sim=cpu", "scene.receiver_hand_open_q.thj0=0.3")
    checkpoint = tmp_path / "model_0.pt"
    assert differences_from_training(cfg, checkpoint) == {}  # no .hydra/ beside it
    _write_training_config(tmp_path, "task.grasp_end_inset=0.05", "task.success_counts_as_timeout=true",
                           "task.log_interval=10", "reward.manipulation_needs_hold=true")  # fmt: skip
    assert differences_from_training(cfg, checkpoint) == {"task.grasp_end_inset": [0.05, None],
                                                          "scene.receiver_hand_open_q.thj0": [0.263, 0.3]}  # fmt: skip
    trained = OmegaConf.load(tmp_path / ".hydra" / "config.yaml")
    del trained.task.grasp_end_inset  # a run from before the key existed
    OmegaConf.save(trained, tmp_path / ".hydra" / "config.yaml")
    assert differences_from_training(cfg, checkpoint) == {"scene.receiver_hand_open_q.thj0": [0.263, 0.3]}


@pytest.mark.slow
def test_fitting_checkpoint_is_evaluated(tmp_path):
    """A run dir's latest checkpoint is evaluated; the task key its run was trained with otherwise is reported in
    eval.json and eval.md."""
    from handover.evaluate import run_evaluation

    cfg = compose_evaluate(*SMALL, f"checkpoint={tmp_path}")  # a run dir: its latest model_<it>.pt
    _save_checkpoint(cfg, {"policy": POLICY_OBS_DIM}, tmp_path / "model_0.pt")
    _write_training_config(tmp_path, "task.grasp_end_inset=0.05", *SMALL[2:])
    summary = run_evaluation(cfg, tmp_path / "eval")
    assert summary["episodes"] == 4 and summary["config"]["policy"] == "checkpoint"
    assert summary["config"]["differs_from_training"] == {"task.grasp_end_inset": [0.05, None]}
    assert "`task.grasp_end_inset` 0.05 → None" in (tmp_path / "eval" / "eval.md").read_text()
    assert (tmp_path / "eval" / "eval.json").exists() and (tmp_path / "eval" / "eval.md").exists()
    assert len(read_tables(tmp_path / "eval" / "eval.mcap")["episodes"]["world"]) == 4
    with pytest.raises(FileExistsError, match=r"already holds eval\.json, eval\.md, eval\.mcap"):
        run_evaluation(cfg, tmp_path / "eval")  # refused before anything is built


@pytest.mark.slow
def test_privileged_actor_is_fed_the_groups_it_was_trained_on(tmp_path):
    """An actor trained on ``[policy, critic]`` (docs/training.md, beyond the paper) gets both groups again: fed
    the 17 policy values alone, its checkpoint would be refused as another observation size."""
    from handover.evaluate import run_evaluation

    privileged = ["task.critic_obs=true", "agent.obs_groups.actor=[policy,critic]",
                  "agent.obs_groups.critic=[policy,critic]"]  # fmt: skip
    cfg = compose_evaluate(*SMALL, *privileged, f"checkpoint={tmp_path / 'model_0.pt'}")
    _save_checkpoint(cfg, {"policy": POLICY_OBS_DIM, "critic": CRITIC_OBS_DIM}, tmp_path / "model_0.pt")
    assert run_evaluation(cfg, tmp_path / "eval")["episodes"] == 4


@pytest.mark.slow
def test_checkpoint_of_another_observation_size_is_refused(tmp_path):
    from handover.evaluate import run_evaluation
    from handover.runner import CheckpointMismatchError

    cfg = compose_evaluate(*SMALL, f"checkpoint={tmp_path / 'model_0.pt'}")
    _save_checkpoint(cfg, {"policy": 5}, tmp_path / "model_0.pt")
    mismatch = r"actor\.mlp\.0\.weight: checkpoint \(\d+, 5\), model \(\d+, 17\)"
    with pytest.raises(CheckpointMismatchError, match=mismatch):
        run_evaluation(cfg, tmp_path)
    assert not (tmp_path / "eval.json").exists()


def test_sampled_actions_are_drawn_around_the_mean(tmp_path):
    """``actions=sampled`` draws each action from the checkpoint's Gaussian (here its initial std of 1), centred on
    the action ``actions=mean`` repeats exactly."""
    from handover.evaluate import _checkpoint_policy

    cfg = compose_evaluate(*SMALL)
    _save_checkpoint(cfg, {"policy": POLICY_OBS_DIM}, tmp_path / "model_0.pt")
    env = _ObsOnlyEnv({"policy": POLICY_OBS_DIM})
    obs = TensorDict({"policy": torch.randn(2, POLICY_OBS_DIM, generator=torch.Generator().manual_seed(0))},
                     batch_size=[2])  # fmt: skip
    mean_policy = _checkpoint_policy(cfg, tmp_path / "model_0.pt", env, "cpu")
    cfg.actions = "sampled"
    sampled_policy = _checkpoint_policy(cfg, tmp_path / "model_0.pt", env, "cpu")
    with torch.inference_mode():
        mean = mean_policy(obs)
        torch.testing.assert_close(mean_policy(obs), mean, rtol=0, atol=0)
        torch.manual_seed(0)  # the draws come from torch's global generator: the same on every run
        draws = torch.stack([sampled_policy(obs) for _ in range(4000)])
    assert draws.shape == (4000, 2, 9)
    torch.testing.assert_close(draws.mean(0), mean, rtol=0, atol=4 / 4000**0.5)  # 4 standard errors
    torch.testing.assert_close(draws.std(0), torch.ones_like(mean), rtol=0, atol=0.05)


@pytest.mark.parametrize(("overrides", "message"), [
    (["actions=noisy"], r"actions must be one of mean, sampled, got 'noisy'"),
    (["policy=scripted", "actions=sampled"], r"actions=sampled needs policy=checkpoint"),
])  # fmt: skip
def test_bad_actions_are_refused_before_anything_is_written(tmp_path, overrides, message):
    from handover.evaluate import run_evaluation

    with pytest.raises(ValueError, match=message):
        run_evaluation(compose_evaluate(*SMALL, "checkpoint=unused.pt", *overrides), tmp_path / "eval")
    assert not (tmp_path / "eval").exists()
