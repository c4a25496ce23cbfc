"""HandoverEnv on Warp's CPU device: the RSL-RL VecEnv contract, holding still, resets, bad input."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import torch
import warp as wp
from tensordict import TensorDict

from ._helpers import env_cfg

WORLDS = 4


@pytest.fixture(scope="module")
def env():
    from handover.task import make_env

    return make_env(env_cfg(num_envs=WORLDS))


def _zeros(env) -> torch.Tensor:
    return torch.zeros(env.num_envs, env.num_actions)


def test_vecenv_contract(env, rng):
    from rsl_rl.env import VecEnv

    assert isinstance(env, VecEnv)
    assert (env.num_envs, env.num_actions, env.max_episode_length, env.device) == (WORLDS, 9, 275, "cpu")
    first = env.reset()
    assert isinstance(first, TensorDict) and list(first.keys()) == ["policy"]
    policy = first["policy"].clone()
    assert policy.shape == (WORLDS, 17) and policy.dtype == torch.float32
    for quat in (policy[:, 3:7], policy[:, 10:14]):  # (w, x, y, z), w >= 0
        torch.testing.assert_close(quat.norm(dim=1), torch.ones(WORLDS))
        assert (quat[:, 0] >= 0).all()
    # Joints rounded to 0.1 rad, four per synergy: the means are multiples of 0.025 rad.
    means = policy[:, 14:].numpy() / 0.025
    np.testing.assert_allclose(means, np.round(means), atol=1e-4)

    actions = torch.as_tensor(rng.uniform(-0.3, 0.3, (WORLDS, 9)), dtype=torch.float32)
    obs, rewards, dones, extras = env.step(actions)
    assert obs["policy"].shape == (WORLDS, 17) and rewards.shape == (WORLDS,) and rewards.dtype == torch.float32
    assert dones.shape == (WORLDS,) and dones.dtype == torch.int64 and not dones.any()
    assert extras["time_outs"].shape == (WORLDS,) and extras["time_outs"].dtype == torch.bool
    assert isinstance(extras["log"], dict)  # log_interval 1 without an agent config
    assert env.episode_length_buf.tolist() == [1] * WORLDS and env.episode_length_buf.dtype == torch.int64
    # Returned tensors are copies: the next step leaves them alone (rsl_rl keeps them until stored).
    kept = obs["policy"].clone()
    env.step(actions)
    assert torch.equal(obs["policy"], kept) and not torch.equal(first["policy"], kept)
    assert first["policy"].equal(policy)
    torch.testing.assert_close(env.get_observations()["policy"], env.get_observations()["policy"])


def test_time_out_resets_only_that_world(env):
    env.reset()
    views, sim = env.task_views(), env.scene.torch_views()
    for _ in range(3):
        env.step(_zeros(env))
    counts = views["episode_count"].clone()
    before = sim["joint_q"].clone()
    # As RSL-RL's runner does with init_at_random_ep_len: assign the buffer.
    env.episode_length_buf = torch.tensor([0, env.max_episode_length - 1, 5, 0])
    # Solver counters of the ending episode (3 and 5 steps so far) reach its log, then restart at 0.
    sim["overflow_count"][1], sim["iteration_limit_count"][1] = 3, 5
    _, rewards, dones, extras = env.step(_zeros(env))
    assert dones.tolist() == [0, 1, 0, 0]
    assert extras["time_outs"].tolist() == [False, True, False, False]
    assert env.episode_length_buf.tolist() == [1, 0, 6, 1]
    assert (views["episode_count"] - counts).tolist() == [0, 1, 0, 0]
    # World 1 starts over: receiver at its start pose, giver at the drawn bank pose, at rest.
    q = sim["joint_q"][1]
    receiver, giver = env.scene.receiver, env.scene.giver
    np.testing.assert_allclose(q[receiver.arm_coords], env.cfg.scene.receiver_start_q, atol=1e-5)
    np.testing.assert_allclose(q[giver.arm_coords], env.bank.arm_q.numpy()[views["bank_index"][1]], atol=1e-6)
    assert (sim["joint_qd"][1] == 0).all()
    others = [0, 2, 3]
    assert (sim["joint_q"][others] - before[others]).abs().max() < 1e-2  # stepped on, not reset
    log = extras["log"]
    assert log["/episode/timeout"] == 1.0 and log["/episode/success"] == 0.0 and log["/episode/drop"] == 0.0
    assert log["/episode/length"] == pytest.approx(env.max_episode_length * env.cfg.sim.control_dt)
    substeps = env.cfg.sim.substeps  # the last control step may add one count per physics step
    assert 3 <= log["/episode/contact_overflows"] <= 3 + substeps
    assert 5 <= log["/episode/iteration_limit_steps"] <= 5 + substeps
    assert sim["overflow_count"][1] == 0 and sim["iteration_limit_count"][1] == 0
    for term in ("approach", "contact", "manipulation", "grasp_bonus", "success_bonus"):
        assert f"/reward/{term}" in log
    assert torch.isfinite(rewards).all()


@pytest.mark.parametrize("success_counts_as_timeout", [False, True])
def test_episode_statistics_split_drops_before_and_after_the_grasp(env, success_counts_as_timeout):
    """The ending flags of four crafted episodes: dropped before the grasp, dropped after it, success (slipped),
    time-out.

    A success is bootstrapped like a time-out only when `task.success_counts_as_timeout` asks for it.
    """
    import handover.kernels.episode as ek
    from handover.task.buffers import EpisodeState

    def ints(values):
        return wp.array(values, dtype=wp.int32)

    outcome = ints([ek.OUTCOME_DROP, ek.OUTCOME_DROP | ek.OUTCOME_GRASPED, ek.OUTCOME_SUCCESS | ek.OUTCOME_GRASPED,
                    ek.OUTCOME_TIMEOUT])  # fmt: skip
    episode = EpisodeState.allocate(WORLDS, len(ek.REWARD_TERM_NAMES), "cpu", slip_window_steps=1)
    episode.slipped.assign([True, False, True, False])  # a slipped drop is no slipped success
    log_sum, log_count = (wp.zeros(len(ek.EPISODE_LOG_KEYS), dtype=wp.float32) for _ in range(2))
    dones, time_outs = wp.zeros(WORLDS, dtype=wp.int64), wp.zeros(WORLDS, dtype=wp.bool)
    params = copy.copy(env._params)  # the env's own struct stays as it was built
    params.success_counts_as_timeout = int(success_counts_as_timeout)
    ek.launch_record_episode_end(
        outcome=outcome, terms=wp.zeros((WORLDS, len(ek.REWARD_TERM_NAMES)), dtype=wp.float32),
        grasped=wp.array([False, True, True, False], dtype=wp.bool), hand_distance=wp.zeros(WORLDS, dtype=wp.vec3),
        target_distance=wp.zeros(WORLDS, dtype=wp.vec3), giver_object_force=wp.zeros(WORLDS, dtype=wp.float32),
        overflow_count=ints([0] * WORLDS), iteration_limit_count=ints([0] * WORLDS), params=params,
        reward=wp.zeros(WORLDS, dtype=wp.float32), episode=episode, dones=dones, time_outs=time_outs,
        reset_mask=wp.zeros(WORLDS, dtype=wp.bool), log_sum=log_sum, log_count=log_count,
    )  # fmt: skip
    assert dones.numpy().tolist() == [1, 1, 1, 1]
    assert time_outs.numpy().tolist() == [False, False, success_counts_as_timeout, True]
    rates = dict(zip(ek.EPISODE_LOG_KEYS, log_sum.numpy() / log_count.numpy(), strict=True))
    expected = {"drop": 0.5, "drop_after_grasp": 0.25, "grasp": 0.5, "success": 0.25, "timeout": 0.25,
                "timeout_giver_touching": 0.0, "slipped_success": 0.25}  # fmt: skip
    assert {key: rates[f"/episode/{key}"] for key in expected} == expected


def test_episode_statistics_tell_a_time_out_at_the_target_with_the_giver_touching(env):
    """Four time-outs on their last step: held at the target with the giver touching (the one counted), held
    short of it with the giver touching, at the target with the giver touching but never grasped, and held
    at the target as the giver lets go on that very step (force at the release threshold)."""
    import handover.kernels.episode as ek
    from handover.task.buffers import EpisodeState

    params = env._params
    near, far = 0.5 * params.success_distance, 2.0 * params.success_distance
    release = params.giver_release_force
    log_sum, log_count = (wp.zeros(len(ek.EPISODE_LOG_KEYS), dtype=wp.float32) for _ in range(2))
    timeout = ek.OUTCOME_TIMEOUT | ek.OUTCOME_GRASPED
    ek.launch_record_episode_end(
        outcome=wp.array([timeout, timeout, ek.OUTCOME_TIMEOUT, timeout], dtype=wp.int32),
        terms=wp.zeros((WORLDS, len(ek.REWARD_TERM_NAMES)), dtype=wp.float32),
        grasped=wp.array([True, True, False, True], dtype=wp.bool), hand_distance=wp.zeros(WORLDS, dtype=wp.vec3),
        target_distance=wp.array([(0.1, near, 0.1), (0.1, far, 0.1), (0.1, near, 0.1), (0.1, near, 0.1)],
                                 dtype=wp.vec3),
        giver_object_force=wp.array([release + 0.3, release + 0.3, release + 0.3, release], dtype=wp.float32),
        overflow_count=wp.zeros(WORLDS, dtype=wp.int32), iteration_limit_count=wp.zeros(WORLDS, dtype=wp.int32),
        params=params, reward=wp.zeros(WORLDS, dtype=wp.float32),
        episode=EpisodeState.allocate(WORLDS, len(ek.REWARD_TERM_NAMES), "cpu", slip_window_steps=1),
        dones=wp.zeros(WORLDS, dtype=wp.int64), time_outs=wp.zeros(WORLDS, dtype=wp.bool),
        reset_mask=wp.zeros(WORLDS, dtype=wp.bool), log_sum=log_sum, log_count=log_count,
    )  # fmt: skip
    rates = dict(zip(ek.EPISODE_LOG_KEYS, log_sum.numpy() / log_count.numpy(), strict=True))
    assert rates["/episode/timeout_giver_touching"] == 0.25 and rates["/episode/timeout"] == 1.0


def _object_in_giver_palm(env) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    body_q = env.scene.torch_views()["body_q"].numpy()
    palm, obj = body_q[:, env.scene.giver.palm_body], body_q[:, env.scene.object_body]
    return Rotation.from_quat(palm[:, 3:]).inv().apply(obj[:, :3] - palm[:, :3])


def test_zero_action_holds_still_for_a_whole_episode(env):
    env.reset()
    views, sim = env.task_views(), env.scene.torch_views()
    tool, in_palm = views["tool"].clone(), _object_in_giver_palm(env)
    for step in range(1, env.max_episode_length):
        _, _, dones, _ = env.step(_zeros(env))
        assert not dones.any(), step
        assert (sim["giver_object_force"] > 0).all(), step
        assert not views["grasped"].any()
        if step == 175:
            settled = _object_in_giver_palm(env)
    moved = (views["tool"][:, :3] - tool[:, :3]).norm(dim=1)
    assert moved.max() < 2e-3, moved
    # The grasp is calibrated at the home pose: at other bank poses the object may settle by up
    # to a centimetre or two in the first steps, then it stays put.
    assert np.linalg.norm(_object_in_giver_palm(env) - in_palm, axis=1).max() < 0.025
    assert np.linalg.norm(_object_in_giver_palm(env) - settled, axis=1).max() < 1e-3
    _, _, dones, extras = env.step(_zeros(env))
    assert dones.tolist() == [1] * WORLDS and extras["time_outs"].all()
    assert extras["log"]["/episode/timeout"] == 1.0 and extras["log"]["/episode/grasp"] == 0.0


def test_bad_actions_fail_with_a_clear_message(env):
    env.reset()
    with pytest.raises(ValueError, match=r"shape \(num_envs, 9\) = \(4, 9\), got \(4, 8\)$"):
        env.step(torch.zeros(WORLDS, 8))
    with pytest.raises(ValueError, match="got ndarray"):
        env.step(np.zeros((WORLDS, 9)))
    with pytest.raises(ValueError, match="floating point"):
        env.step(torch.zeros(WORLDS, 9, dtype=torch.int64))
    actions = _zeros(env)
    actions[2, 4] = float("nan")
    with pytest.raises(ValueError, match=r"non-finite actions \(NaN or Inf\) for worlds \[2\]"):
        env.step(actions)
    obs, rewards, _, _ = env.step(_zeros(env))  # the env stays usable
    assert torch.isfinite(obs["policy"]).all() and torch.isfinite(rewards).all()


def test_nonfinite_world_is_reset_and_counted(env):
    env.reset()
    sim = env.scene.torch_views()
    env.step(_zeros(env))
    sim["joint_q"][2, env.scene.receiver.arm_coords[3]] = float("nan")
    obs, rewards, dones, extras = env.step(_zeros(env))
    assert dones.tolist() == [0, 0, 1, 0] and not extras["time_outs"].any()
    assert extras["log"]["/episode/nonfinite_resets"] == 1.0 and "/episode/success" not in extras["log"]
    assert torch.isfinite(rewards).all() and torch.isfinite(obs["policy"]).all()
    obs, rewards, dones, _ = env.step(_zeros(env))
    assert not dones.any() and torch.isfinite(sim["body_q"]).all() and torch.isfinite(obs["policy"]).all()


def test_object_knocked_out_of_the_workspace_ends_the_episode(env):
    """A grasp frame beyond task.object_max_distance from the target is a fail of its own, and the world's next
    observations are its reset's (the far position never reaches the policy)."""
    import handover.kernels.episode as ek

    env.reset()
    sim, views = env.scene.torch_views(), env.task_views()
    env.step(_zeros(env))
    far = env.cfg.task.object_max_distance + 0.5
    sim["joint_q"][1, env.scene.object_coords[2]] += far  # straight up: above drop_height, not dropped
    obs, rewards, dones, extras = env.step(_zeros(env))
    assert dones.tolist() == [0, 1, 0, 0] and not extras["time_outs"].any()
    assert extras["log"]["/episode/fail_object_lost"] == 1.0 and extras["log"]["/episode/drop"] == 0.0
    assert views["outcome"][1] & ek.OUTCOME_OBJECT_LOST and not views["outcome"][[0, 2, 3]].any()
    # observations in the receiver base frame: the reset put the object back within reach
    assert (obs["policy"][:, 7:10].norm(dim=1) < 1.5).all() and torch.isfinite(rewards).all()


def _giver_open_q(env) -> torch.Tensor:
    return wp.to_torch(env._giver_open_q)


def test_giver_hand_opens_from_the_step_after_the_grasp(env):
    """Once grasped, the giver hand targets move towards open at task.giver_release_speed; other worlds stay closed."""
    env.reset()
    views, sim = env.task_views(), env.scene.torch_views()
    giver_hand = env.scene.giver.hand_coords
    env.step(_zeros(env))
    closed = sim["joint_target_q"][:, giver_hand].clone()
    views["grasped"][0] = True  # as the reward kernel sets it on the grasp step
    max_change = env.cfg.task.giver_release_speed * env.cfg.sim.control_dt
    previous = closed[0]
    for _ in range(3):
        env.step(_zeros(env))
        targets = sim["joint_target_q"][:, giver_hand]
        expected = previous + (_giver_open_q(env) - previous).clamp(-max_change, max_change)
        torch.testing.assert_close(targets[0], expected)
        assert torch.equal(targets[1:], closed[1:])
        previous = targets[0].clone()
    assert closed[0, 1] - previous[1] == pytest.approx(3 * max_change)  # index flexion at full speed


def test_instant_release_opens_the_giver_hand_in_one_step():
    """``task.giver_release_speed=inf`` (the paper's code): open targets on the step after the grasp."""
    from handover.task import make_env

    env = make_env(env_cfg(num_envs=2, giver_release_speed=float("inf")))
    env.step(torch.zeros(2, 9))
    env.task_views()["grasped"][0] = True
    env.step(torch.zeros(2, 9))
    targets = env.scene.torch_views()["joint_target_q"][:, env.scene.giver.hand_coords]
    assert torch.equal(targets[0], _giver_open_q(env))


def test_giver_group_reports_the_palm_pose_and_the_grip_the_policy_group_unchanged():
    """``task.giver_obs=true`` adds ``giver`` (beyond the paper): the giver palm pose of the task frames and 1
    while the giver's hand holds the object (it does from the first step: the episode starts in its grasp),
    0 in the observations of a reset. The ``policy`` values stay those of an env without it."""
    from handover.task import make_env

    plain, with_giver = (make_env(env_cfg(num_envs=2, giver_obs=flag)) for flag in (False, True))
    first = with_giver.get_observations()  # those of the reset make_env ends with
    assert list(first.keys()) == ["policy", "giver"] and first["giver"].shape == (2, 8)
    assert first["giver"][:, 7].tolist() == [0.0, 0.0]  # a reset step: the force was the ended episode's
    for _ in range(3):
        (obs, *_), (expected, *_) = (env.step(torch.zeros(2, 9)) for env in (with_giver, plain))
        assert torch.equal(obs["policy"], expected["policy"])
        palm = with_giver.task_views()["giver"]  # (p, q xyzw)
        wxyz = palm[:, [6, 3, 4, 5]] * torch.where(palm[:, 6:7] < 0, -1.0, 1.0)
        torch.testing.assert_close(obs["giver"][:, :7], torch.cat([palm[:, :3], wxyz], dim=1))
        assert (with_giver.scene.torch_views()["giver_object_force"] > 0).all()
        assert obs["giver"][:, 7].tolist() == [1.0, 1.0]


def test_touch_group_reports_the_hand_joints_and_its_contacts_the_policy_group_unchanged():
    """``task.touch_obs=true`` adds ``touch`` (beyond the paper): the receiver hand's 16 joint angles and its
    contact sensors, 0 in the observations of a reset; the critic group's columns of the same values. The
    ``policy`` values stay those of an env without it. The scripted receiver acts, so that the hand closes on
    the object and the contact columns turn on."""
    from handover.scripted import ScriptedPolicy, ScriptedReceiver
    from handover.task import make_env

    plain, touching = (make_env(env_cfg(num_envs=2, touch_obs=flag, critic_obs=flag)) for flag in (False, True))
    policy = ScriptedPolicy(touching, ScriptedReceiver())
    hand, sensors = touching.scene.receiver.hand_coords, touching.task_views()["contact"].shape[1]
    critic_touch = slice(6 + 6 + 7, 6 + 6 + 7 + len(hand) + sensors)  # after the velocities and the giver palm
    obs = touching.get_observations()  # those of the reset make_env ends with
    assert list(obs.keys()) == ["policy", "critic", "touch"] and obs["touch"].shape == (2, len(hand) + sensors)
    assert obs["touch"][:, len(hand):].eq(0).all()
    touched = torch.zeros(2, dtype=torch.bool)
    for _ in range(80):
        actions = policy(obs["policy"])
        (obs, *_), (expected, *_) = (env.step(actions) for env in (touching, plain))
        assert torch.equal(obs["policy"], expected["policy"])
        joint_q, contact = touching.scene.torch_views()["joint_q"], touching.task_views()["contact"]
        torch.testing.assert_close(obs["touch"][:, :len(hand)], joint_q[:, hand], rtol=0, atol=0)
        assert torch.equal(obs["touch"][:, len(hand):], contact.float())
        assert torch.equal(obs["touch"], obs["critic"][:, critic_touch])
        touched |= contact.any(dim=1)
    assert touched.all(), "the scripted grasp should touch the object in every world"


def test_object_group_names_the_object_on_every_step_the_policy_group_unchanged():
    """``task.object_obs=true`` adds ``object`` (beyond the paper): shape (1 cylinder, 0 box), length and width
    [m] of TASK.md §7's objects, the same in every world from the reset on."""
    from handover.task import make_env

    plain = make_env(env_cfg(num_envs=2))
    prism, short_cylinder = (make_env(env_cfg(num_envs=2, object_name=name, object_obs=True))
                             for name in ("prism", "short_cylinder"))  # fmt: skip
    expected = {prism: [0.0, 0.45, 0.035], short_cylinder: [1.0, 0.35, 0.038]}
    for env, features in expected.items():
        obs = env.get_observations()
        assert list(obs.keys()) == ["policy", "object"]
        torch.testing.assert_close(obs["object"], torch.tensor([features] * 2))
    short_cylinder.task_views()["grasped"][0] = True  # its world 0's giver hand opens: the group stays
    for _ in range(3):
        (obs, *_), (expected_obs, *_) = (e.step(torch.zeros(2, 9)) for e in (prism, plain))
        assert torch.equal(obs["policy"], expected_obs["policy"])
        torch.testing.assert_close(obs["object"], torch.tensor([expected[prism]] * 2))
        torch.testing.assert_close(short_cylinder.step(torch.zeros(2, 9))[0]["object"],
                                   torch.tensor([expected[short_cylinder]] * 2))  # fmt: skip


def test_grasp_end_inset_moves_the_grasp_frame_along_the_object():
    """``task.grasp_end_inset=0.05`` puts the short prism's grasp frame 0.125 m from its centre towards the lower
    end (5 cm inside its end face), instead of the 0.175 m (its end face) of ``object.grasp_offset``."""
    from scipy.spatial.transform import Rotation

    from handover.task import make_env

    env = make_env(env_cfg(num_envs=2, object_name="short_prism", grasp_end_inset=0.05))
    env.step(torch.zeros(2, 9))
    views, body_q = env.task_views(), env.scene.torch_views()["body_q"].double().numpy()
    palm_world, obj = body_q[:, env.scene.giver.palm_body], body_q[:, env.scene.object_body]
    palm_base, grasp_base = views["giver"].double().numpy(), views["grasp"].double().numpy()
    # The receiver base frame in the world, from the giver palm's pose in both frames.
    base_r = Rotation.from_quat(palm_world[:, 3:]) * Rotation.from_quat(palm_base[:, 3:]).inv()
    grasp_world = palm_world[:, :3] + base_r.apply(grasp_base[:, :3] - palm_base[:, :3])
    in_object = Rotation.from_quat(obj[:, 3:]).inv().apply(grasp_world - obj[:, :3])
    np.testing.assert_allclose(in_object, [[0.0, 0.0, -0.125]] * 2, atol=1e-5)
