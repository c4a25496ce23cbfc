"""The env's giver slip (``task_views()["slipped"]``, ``/episode/slipped_success``) is the evaluation's
interpenetration rule, and ``reward.success_bonus_needs_clean`` pays the success bonus only to a clean handover:
the scripted receiver's handovers of the cylinder on the CPU, episode by episode against ``EpisodeTracker``."""

import numpy as np
import torch

from handover.evaluation import EpisodeTracker, Thresholds, episode_quota
from handover.kernels import episode as ek
from handover.scripted import ScriptedPolicy, receiver_from_config
from handover.sim.config import compose_config
from handover.task import make_env

WORLDS, SLIP_SPEED, BONUS = 8, 0.45, 1000.0
"""8 worlds, one episode each; a slip speed between these handovers' largest speeds in the giver palm frame (0.43
to 0.57 m/s), so some slip and some do not; a bonus larger than any other step's reward."""


def test_slip_and_the_clean_success_bonus_follow_the_evaluations_measure():
    overrides = ["sim=cpu", f"sim.num_envs={WORLDS}", "task.bank_size=64", "seed=1000", "object=cylinder",
                 f"task.slip_speed={SLIP_SPEED}", "task.log_interval=1", "reward.success_bonus_needs_clean=true",
                 f"reward.success_bonus={BONUS}"]  # fmt: skip
    cfg = compose_config(overrides, "evaluate")
    env = make_env(cfg)
    policy = ScriptedPolicy(env, receiver_from_config(cfg))
    bodies, views = env.scene.torch_views(), env.task_views()
    obj, palm = env.scene.object_body, env.scene.giver.palm_body
    tracker = EpisodeTracker(episode_quota(WORLDS, WORLDS), env.cfg.sim.control_dt, Thresholds(), gamma=0.99)
    obs = env.restart()
    tracker.start(bodies["body_q"][:, obj, :3], bodies["body_q"][:, palm])
    slipped_before = torch.zeros(WORLDS, dtype=torch.bool)  # the env's flag before the ending step
    paid, logged_slipped_successes = torch.zeros(WORLDS, dtype=torch.bool), 0.0
    while tracker.pending.any():
        pending = tracker.pending.clone()
        obs, rewards, dones, extras = env.step(policy(obs["policy"]))
        tracker.update(dones, views["outcome"], bodies["body_q"][:, obj, :3], bodies["body_q"][:, palm],
                       bodies["giver_object_force"], bodies["overflow_count"], rewards, views["grasp_step"],
                       views["target_distance"][:, 1] < env.cfg.task.success_distance)  # fmt: skip
        ended = pending & (dones > 0)
        paid |= ended & (rewards > BONUS / 2)
        # the share of the episodes that ended on this step (the key is absent on a step that ended none)
        logged_slipped_successes += extras["log"].get("/episode/slipped_success", 0.0) * int(dones.sum())
        slipped_before = torch.where(pending & ~ended, views["slipped"], slipped_before)

    records = tracker.records()
    success = np.array([r.outcome_bits & ek.OUTCOME_SUCCESS != 0 for r in records])
    measured = np.array([r.max_speed_in_giver_frame for r in records])
    assert np.abs(measured - SLIP_SPEED).min() > 1e-4, "too near the threshold for float32 to tell"
    np.testing.assert_array_equal(slipped_before.numpy(), measured > SLIP_SPEED)
    clean, slipped = success & (measured <= SLIP_SPEED), success & (measured > SLIP_SPEED)
    assert clean.any() and slipped.any(), "the episodes must hold clean and slipped successes"
    np.testing.assert_array_equal(paid.numpy(), clean)
    assert logged_slipped_successes == slipped.sum()
