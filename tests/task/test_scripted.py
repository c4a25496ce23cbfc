"""The scripted receiver hands the prism over, and the giver lets go only after the grasp."""

from __future__ import annotations

import torch

from ._helpers import env_cfg

WORLDS = 32


def test_scripted_receiver_hands_the_prism_over():
    from handover.assets import HAND_JOINTS
    from handover.scripted import run_scripted
    from handover.task import make_env

    env = make_env(env_cfg(num_envs=WORLDS, bank_size=256))  # the task's 275-step (3 s) episode
    assert env.max_episode_length == 275
    views, sim = env.task_views(), env.scene.torch_views()
    hand = env.scene.giver.hand_coords
    grip = torch.tensor([env.cfg.object.giver_hand_target.get(n, 0.0) for n in HAND_JOINTS])
    dofs = env.scene.giver.hand_dofs
    lower, upper = (torch.as_tensor(a.numpy()[dofs]) for a in (env.scene.model.joint_limit_lower,
                                                               env.scene.model.joint_limit_upper))  # fmt: skip
    open_q = torch.tensor([env.cfg.scene.receiver_hand_open_q.get(n, 0.0) for n in HAND_JOINTS]).clip(lower, upper)
    max_change = env.cfg.task.giver_release_speed * env.cfg.sim.control_dt
    grasped_before = torch.zeros(WORLDS, dtype=torch.bool)
    previous = grip.expand(WORLDS, -1).clone()
    opening, fully_open = [], []

    def check_giver_hand(dones: torch.Tensor) -> None:
        # From the step after the grasp the targets move towards open at the release speed; closed
        # before it and again after a reset.
        should_open = grasped_before & (dones == 0)
        targets = sim["joint_target_q"][:, hand]
        expected = previous + (open_q - previous).clamp(-max_change, max_change)
        torch.testing.assert_close(targets[should_open], expected[should_open])
        torch.testing.assert_close(targets[~should_open], grip.expand(int((~should_open).sum()), -1))
        opening.append(int(should_open.sum()))
        fully_open.append(int(torch.isclose(targets, open_q).all(dim=1).sum()))
        previous.copy_(targets)
        grasped_before.copy_(views["grasped"])

    rates = run_scripted(env, on_step=check_giver_hand)
    print(f"scripted receiver, prism, {WORLDS} worlds, 275 steps: {rates}")
    assert max(opening) > 0 and max(fully_open) > 0  # both branches were checked, and hands opened fully
    # A random policy never completes a handover (the grasp alone needs the thumb and a finger on the
    # object). Measured (seed 0, CPU): success 31/32, grasp 32/32; 86 % over 64 worlds (docs/task.md).
    assert rates["success"] >= 0.5 and rates["grasp"] >= 0.8
