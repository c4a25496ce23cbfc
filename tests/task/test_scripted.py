"""The scripted receiver: its phases from the observation alone, and it hands the prism over while the giver
lets go only after the grasp."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
from reference.scripted_ref import scripted_actions
from scipy.spatial.transform import Rotation

from ._helpers import env_cfg

WORLDS = 32
STEPS = {"translation_step": 0.02, "rotation_step": math.radians(8.5)}
HAND_IS_TOOL = torch.tensor([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])  # hand frame in the tool frame (p, q xyzw)


def _obs(hand_x: float, roll: float, synergies: tuple[float, float, float], hand_y: float = 0.0,
         hand_z: float = 0.0) -> list[float]:  # fmt: skip
    """Policy observations with the grasp frame at the origin (identity, its palm normal along +x, the object's
    long axis towards its centre along +y, the fingers along +z) and the hand (= tool) frame at (``hand_x``,
    ``hand_y``, ``hand_z``), rolled by ``roll`` about x; quaternions wxyz."""
    hand_q = [math.cos(roll / 2), math.sin(roll / 2), 0.0, 0.0]
    return [hand_x, hand_y, hand_z, *hand_q, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, *synergies]


def test_scripted_receiver_reads_its_phase_from_the_observation():
    from handover.scripted import ScriptedReceiver

    receiver = ScriptedReceiver()
    preshape, closing, closed, settled = (1.0, 0.8, 0.8), (1.2, 1.0, 0.7), (1.5, 1.3, 1.0), (1.5, 1.5, 1.0)
    obs = torch.tensor([
        _obs(-0.08, 0.0, preshape),    # aligned at the pre-grasp point: move in at full speed
        _obs(-0.045, 0.25, preshape),  # 2.5 tolerances off: the goal is halfway back, so only turn
        _obs(-0.01, 0.45, preshape),   # at the grasp point but 4.5 tolerances off: back to the pre-grasp point
        _obs(-0.01, 0.0, preshape),    # at the grasp point, aligned: close, arm still
        _obs(-0.04, 0.0, closing),     # fingers closing, the object moved off: go on closing, arm still
        _obs(-0.01, 0.0, closed),      # closed, the giver not yet let go (second synergy short): wait
        _obs(-0.01, 0.0, settled),     # closed and settled: carry, slowly
    ])  # fmt: skip
    target = torch.tensor([[0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 1.0]]).expand(len(obs), -1)  # 10 cm above
    actions = receiver.act(obs, HAND_IS_TOOL, target, **STEPS)

    arm, fingers = actions[:, :6], actions[:, 6:]
    x, roll, z = torch.eye(6)[0], torch.eye(6)[3], torch.eye(6)[2]
    torch.testing.assert_close(arm[0], x)  # 7 cm to go at a gain of 0.8: clipped to a full step
    torch.testing.assert_close(fingers[0], torch.zeros(3))  # at the preshape already
    torch.testing.assert_close(arm[1, :3], torch.zeros(3))
    assert arm[1, 3] < -0.9 and arm[1, 4:].abs().max() < 1e-6
    torch.testing.assert_close(arm[2], -x - roll)
    for still in (3, 4, 5):
        torch.testing.assert_close(arm[still], torch.zeros(6))
        torch.testing.assert_close(fingers[still], torch.ones(3))
    torch.testing.assert_close(arm[6], receiver.carry_speed * z)
    torch.testing.assert_close(fingers[6], torch.ones(3))
    # No memory: the same observations in another order and again give the same actions.
    torch.testing.assert_close(receiver.act(obs.flip(0), HAND_IS_TOOL, target, **STEPS), actions.flip(0))


def test_grasp_shift_moves_where_the_hand_closes_but_not_what_is_carried():
    from handover.scripted import ScriptedReceiver

    receiver = ScriptedReceiver(grasp_shift=0.03)
    preshape, settled = (1.0, 0.8, 0.8), (1.5, 1.5, 1.0)
    obs = torch.tensor([
        _obs(-0.01, 0.0, preshape, hand_y=0.03),  # at the shifted grasp point, aligned: close, arm still
        _obs(-0.01, 0.0, preshape),               # at the grasp frame itself: 3 tolerances off the shifted axis
        _obs(-0.01, 0.0, settled, hand_y=0.03),   # carrying: the grasp frame, not the hand's point, to the target
    ])  # fmt: skip
    target = torch.tensor([[0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 1.0]]).expand(len(obs), -1)
    actions = receiver.act(obs, HAND_IS_TOOL, target, **STEPS)

    torch.testing.assert_close(actions[0], torch.cat([torch.zeros(6), torch.ones(3)]))
    assert actions[1, 1] > 0.5 and actions[1, 0] < 0  # towards the shifted axis, and back off along the normal
    torch.testing.assert_close(actions[2, :6], receiver.carry_speed * torch.eye(6)[2])


def test_finger_shift_closes_with_the_object_nearer_the_fingers():
    from handover.scripted import ScriptedReceiver

    receiver = ScriptedReceiver(finger_shift=0.01)
    preshape, settled = (1.0, 0.8, 0.8), (1.5, 1.5, 1.0)
    obs = torch.tensor([
        _obs(-0.01, 0.0, preshape, hand_z=-0.01),  # 1 cm back along the fingers from the grasp frame: close, arm still
        _obs(-0.01, 0.0, preshape),                # hand frame on the grasp frame: 1 tolerance off, not yet closing
        _obs(-0.01, 0.0, settled, hand_z=-0.01),   # carrying: the grasp frame to the target, as without the shift
    ])  # fmt: skip
    target = torch.tensor([[0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 1.0]]).expand(len(obs), -1)
    actions = receiver.act(obs, HAND_IS_TOOL, target, **STEPS)

    torch.testing.assert_close(actions[0], torch.cat([torch.zeros(6), torch.ones(3)]))
    assert actions[1, 2] < -0.3 and actions[1, 6:].abs().max() < 1e-6  # back along the fingers, hand at the preshape
    unshifted = ScriptedReceiver().act(obs[2:], HAND_IS_TOOL, target[2:], **STEPS)
    torch.testing.assert_close(actions[2:], unshifted)


@pytest.mark.parametrize("shifts", [(0.0, 0.0), (0.02, 0.01)])
def test_scripted_receiver_matches_its_float64_numpy_reference(shifts):
    """On random poses around a random grasp frame, in all three phases, with any hand frame in the tool frame
    and a non-unit observed tool quaternion (observation noise), the torch receiver gives the reference's actions."""
    from handover.scripted import ScriptedReceiver

    rng = np.random.default_rng(7)
    n = 600
    receiver = ScriptedReceiver(grasp_shift=shifts[0], finger_shift=shifts[1])
    grasp = Rotation.random(n, random_state=1)
    grasp_p = rng.uniform(-0.5, 0.5, (n, 3))
    # Hands from a few millimetres to a pre-grasp distance off the grasp point, turned up to 0.3 rad.
    hand_p = grasp_p + grasp.apply([-receiver.grasp_standoff, 0.0, 0.0]) + rng.normal(0.0, 0.02, (n, 3)) * rng.choice(
        [0.1, 1.0, 3.0], (n, 1))
    hand = grasp * Rotation.from_rotvec(rng.normal(0.0, 0.1, (n, 3)))
    in_tool = np.concatenate([rng.normal(0.0, 0.05, 3), Rotation.random(random_state=2).as_quat()])
    tool = hand * Rotation.from_quat(in_tool[3:]).inv()
    tool_p = hand_p - tool.apply(in_tool[:3])
    synergies = rng.uniform(0.7, 1.6, (n, 3))
    synergies[::3, :2] = rng.uniform(1.4, 1.6, (len(synergies[::3]), 2))  # closed, mostly settled: carrying
    target = np.concatenate([rng.uniform(-0.5, 0.5, (n, 3)), Rotation.random(n, random_state=3).as_quat()], axis=1)
    wxyz = [3, 0, 1, 2]
    scale = rng.uniform(0.98, 1.02, (n, 1))
    obs = np.concatenate([tool_p, scale * tool.as_quat()[:, wxyz], grasp_p, grasp.as_quat()[:, wxyz], synergies], 1)

    # The reference reads the float32 observations the receiver is given.
    expected, phase = scripted_actions(receiver, obs.astype(np.float32).astype(np.float64), in_tool, target, **STEPS)
    got = receiver.act(torch.tensor(obs, dtype=torch.float32), torch.tensor(in_tool), torch.tensor(target), **STEPS)
    assert got.dtype == torch.float32 and got.shape == (n, 9)
    np.testing.assert_allclose(got.numpy(), expected, rtol=0, atol=1e-6)
    print(f"phases {np.bincount(phase, minlength=3)}, max error {np.abs(got.numpy() - expected).max():.1e}")
    assert np.bincount(phase, minlength=3).min() > 50  # every phase well sampled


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


def test_by_object_replaces_values_in_its_objects_worlds_only():
    """A closed hand whose second synergy (1.3) is past the cylinder's settled flexion but short of the
    default's: the cylinder's receiver carries, every other object's waits with the arm still."""
    from handover.scripted import ScriptedReceiver

    receiver = ScriptedReceiver(by_object={"cylinder": {"settled_flexion": 1.2, "carry_speed": 0.3}})
    cylinder = receiver.for_object("cylinder")
    assert cylinder == ScriptedReceiver(settled_flexion=1.2, carry_speed=0.3)
    assert receiver.for_object("prism") == ScriptedReceiver(by_object=receiver.by_object)
    obs = torch.tensor([_obs(-0.01, 0.0, (1.5, 1.3, 1.0))])
    target = torch.tensor([[0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 1.0]])
    torch.testing.assert_close(cylinder.act(obs, HAND_IS_TOOL, target, **STEPS)[0, :6], 0.3 * torch.eye(6)[2])
    for name in ("prism", "short_cylinder"):
        waiting = receiver.for_object(name).act(obs, HAND_IS_TOOL, target, **STEPS)
        torch.testing.assert_close(waiting[0], torch.tensor([0.0] * 6 + [1.0] * 3))


@pytest.mark.parametrize("config_name", ["imitate", "evaluate"])
def test_scripted_group_mirrors_the_receiver(config_name):
    from handover.scripted import ScriptedReceiver, receiver_from_config
    from handover.sim.config import compose_config

    assert receiver_from_config(compose_config([], config_name)) == ScriptedReceiver()
    changed = receiver_from_config(compose_config(["scripted.carry_speed=0.3"], config_name))
    assert changed == ScriptedReceiver(carry_speed=0.3)
    per_object = receiver_from_config(compose_config(["+scripted.by_object.cylinder.settled_flexion=1.2"], config_name))
    assert per_object == ScriptedReceiver(by_object={"cylinder": {"settled_flexion": 1.2}})


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("+scripted.speed=1", r"unknown ScriptedReceiver keys \['speed'\]; allowed: \['by_object', 'carry_speed'"),
        ("scripted.funnel_width=0", r"scripted.funnel_width=0 must be > 0"),
        ("scripted.carry_speed=-0.2", r"scripted.carry_speed=-0.2 must be > 0"),
        ("scripted.preshape=[1.0,0.8]", r"scripted.preshape=\[1.0, 0.8\] must hold 3 synergy means"),
        ("+scripted.by_object.cube.settled_flexion=1.2",
         r"scripted.by_object names object 'cube'; allowed: \['cylinder', 'prism', 'short_cylinder', 'short_prism'\]"),
        ("+scripted.by_object.cylinder.speed=1",
         r"scripted.by_object.cylinder replaces unknown values \['speed'\]; allowed: \['carry_speed'"),
        ("+scripted.by_object.cylinder.by_object={}", r"unknown values \['by_object'\]"),
        ("+scripted.by_object.prism.carry_speed=0", r"scripted.by_object.prism: scripted.carry_speed=0 must be > 0"),
    ],
)
def test_bad_scripted_config_fails_clearly(override, message):
    from handover.scripted import receiver_from_config
    from handover.sim.config import compose_config

    with pytest.raises(ValueError, match=message):
        receiver_from_config(compose_config([override], "imitate"))


def test_scripted_labels_give_each_object_its_own_expert():
    """A MultiObjectEnv's labels are each object's ScriptedPolicy on that object's exact observations, in the
    batch's world order, and they stay so as the worlds move apart."""
    from handover.scripted import ScriptedPolicy, ScriptedReceiver, scripted_labels
    from handover.task import make_env
    from handover.task.multi_object import MultiObjectEnv

    envs = {name: make_env(env_cfg(num_envs=2, seed=3, object_name=name)) for name in ("prism", "cylinder")}
    multi = MultiObjectEnv(envs)
    receiver = ScriptedReceiver(by_object={"cylinder": {"settled_flexion": 1.2}})
    labels = scripted_labels(multi, receiver)
    policies = [(env, ScriptedPolicy(env, receiver)) for env in envs.values()]
    assert [policy.controller.settled_flexion for _, policy in policies] == [1.45, 1.2]
    for _ in range(3):
        expected = torch.cat([policy(env.exact_policy_observations()) for env, policy in policies])
        got = labels()
        assert got.shape == (multi.num_envs, multi.num_actions)
        assert torch.equal(got, expected)
        multi.step(got)
