"""A hand-written receiver: ``python -m handover.scripted object=prism num_envs=64 [overrides]``.

It reads only the policy observations (tool and grasp frame poses in the receiver base frame) plus
two constants of the env (the hand frame in the tool frame, the target), and per world: moves the
hand frame towards a pre-grasp pose behind the grasp frame along the palm normal with the grasp
frame's orientation and, the better aligned, the closer to the grasp point; there closes the three
synergies, then carries the object to the target while squeezing. It prints the outcome rates of
each world's first episode. Overrides are Hydra overrides of ``conf/imitate.yaml``, where it is the expert
(``object=cylinder``, ``perturbation=moving_giver``, ``task.bank_size=512``, ``scripted.carry_speed=0.3``).
"""

from __future__ import annotations

import dataclasses
import sys
from collections.abc import Callable
from dataclasses import dataclass, field

import torch
from omegaconf import DictConfig

from handover import rotations as rot
from handover.sim.config import group_choices, node_to

APPROACH, CLOSE, CARRY = range(3)


@dataclass(kw_only=True)
class ScriptedReceiver:
    """Gains and thresholds of the scripted controller (metres, radians; flexions are synergy means [rad]);
    Hydra group ``scripted`` (conf/scripted/default.yaml mirrors the defaults).

    It keeps no state: every step its phase is read from the observation alone. So an actor can imitate it
    exactly, and it labels any state (DAgger's) with the action of that state's phase. An earlier version
    ran a phase machine with timers; on the same 128 worlds it handed over 86.7 % against this one's 93.0 %
    (docs/task.md, "The scripted receiver").
    """

    pre_grasp_distance: float = 0.08
    """How far behind the grasp frame, along its x axis (the palm normal), the approach aims [m]."""
    grasp_standoff: float = 0.01
    """How far short of the grasp frame, along its x (the palm normal), the hand frame stops [m]: room for the
    fingers to close (1 cm past the grasp frame instead, most objects slipped out of the squeeze)."""
    grasp_shift: float = 0.0
    """How far along the object's long axis towards its centre (the grasp frame's y) the hand closes [m],
    from the grasp frame. The grasp frame sits 0.175 m from the centre of every object (TASK.md §4), at
    the very end of the 0.35 m ones, where the closing fingers often find too little to hold."""
    finger_shift: float = 0.0
    """How far along the fingers (the hand frame's z) from the hand frame the hand closes [m]. The hand frame
    sits 3.6 cm below the finger-base line; 0.01 closes with the object nearer the finger roots, where the giver's
    calibrated grasp holds the cylinders. With ``settled_flexion`` 1.40 it handed the cylinders over 9-11 points
    more often (shift 0) at 1-7 points fewer prisms, within the noise (docs/task.md, "The scripted receiver")."""
    position_tolerance: float = 0.01
    """Offset [m] of the hand frame from the axis it closes along (the grasp frame's x, moved by
    ``grasp_shift`` and ``finger_shift``) that counts as aligned."""
    rotation_tolerance: float = 0.1
    """Angle [rad] between the hand and grasp frames that counts as aligned."""
    funnel_width: float = 3.0
    """Misalignment, in tolerances beyond one (the larger of the two ratios), over which the hand's goal
    slides from the grasp point back to the pre-grasp point: "align, then move in" without a switch that
    flips back and forth (width 1 handed over 82.8 % and 2 85.9 % of 64 worlds, 3 92.2 % of 128)."""
    close_tolerance: float = 0.006
    """Hand frame this close to its grasp point [m], and aligned: the fingers close, the arm holds still."""
    closing_flexion: float = 1.1
    """First synergy above this: the fingers have begun to close (the preshape stops at 1.0). They go on
    closing with the arm still, also when the object moved off the grasp point meanwhile."""
    closed_flexion: float = 1.4
    """First synergy at this: the hand is closed on the object."""
    settled_flexion: float = 1.45
    """Second synergy at this, the first closed: carry. The second synergy goes on closing for about 30
    steps after the first is stopped by the object (the timer version carrying at once handed the prism over
    in 76.6 % instead of 85.9 %). It is no clock of the giver's release: when the carry begins, the giver's
    opened hand still touches the object in 97 % of the cylinder worlds. 1.20, carrying sooner, drops the
    cylinders less but pulls the prism through the giver's fingers (interpenetrations), so neither value suits
    every object (docs/task.md, "The scripted receiver")."""
    gain: float = 0.8
    """Fraction of the remaining pose error commanded per step."""
    carry_speed: float = 0.2
    """Action limit while carrying (of the full 0.02 m / 8.5 deg per step): 0.37 m/s along an axis, under
    the 0.5 m/s at which an object pulled through the giver's fingers counts as interpenetration
    (docs/evaluation.md). At 0.3 a quarter of the evaluated handovers were indeterminations."""
    preshape: tuple[float, float, float] = (1.0, 0.8, 0.8)
    """Synergy means [rad] the hand curls to while approaching: the fingers stay clear of the object."""
    by_object: dict[str, dict[str, float]] = field(default_factory=dict)
    """Per object (a conf/object preset's name), values that replace the ones above in that object's worlds.
    ``+scripted.by_object.cylinder.settled_flexion=1.2 +scripted.by_object.short_cylinder.settled_flexion=1.2``
    (``+``: Hydra adds keys to the empty mapping) carries the cylinders sooner, where they drop less, and the
    prisms at 1.45, which 1.20 pulls through the giver's fingers. The policy sees no object identity, so an
    actor imitating such an expert must tell the objects apart by what it does see (docs/task.md, "The
    scripted receiver")."""

    def __post_init__(self) -> None:
        positive = ("pre_grasp_distance", "position_tolerance", "rotation_tolerance", "funnel_width",
                    "close_tolerance", "gain", "carry_speed")  # fmt: skip
        for name in positive:
            if not getattr(self, name) > 0:
                raise ValueError(f"scripted.{name}={getattr(self, name)!r} must be > 0")
        if len(self.preshape) != 3:
            raise ValueError(f"scripted.preshape={list(self.preshape)} must hold 3 synergy means")
        objects = group_choices("object")
        values = sorted(f.name for f in dataclasses.fields(self) if f.name != "by_object")
        for name, replaced in self.by_object.items():
            if name not in objects:
                raise ValueError(f"scripted.by_object names object {name!r}; allowed: {objects}")
            unknown = sorted(set(replaced) - set(values))
            if unknown:
                raise ValueError(f"scripted.by_object.{name} replaces unknown values {unknown}; allowed: {values}")
            try:
                self.for_object(name)
            except ValueError as error:
                raise ValueError(f"scripted.by_object.{name}: {error}") from None

    def for_object(self, name: str) -> ScriptedReceiver:
        """This receiver with ``by_object[name]``'s values (itself where ``by_object`` names no ``name``)."""
        replaced = self.by_object.get(name)
        return dataclasses.replace(self, by_object={}, **replaced) if replaced else self

    def act(self, obs: torch.Tensor, hand_in_tool: torch.Tensor, target: torch.Tensor, *, translation_step: float,
            rotation_step: float) -> torch.Tensor:  # fmt: skip
        """Actions (N, 9) from the policy observations (N, 17); ``hand_in_tool``, ``target``: (p, q xyzw).

        In float64 torch on the observations' device: labelling every rollout state beside PPO
        (``expert.coef``) costs no copy to the host."""
        obs = obs.double()
        tool_p, tool_q = _pose_from_obs(obs[:, 0:7])
        grasp_p, grasp_q = _pose_from_obs(obs[:, 7:14])
        synergies = obs[:, 14:17]
        hand_in_tool = hand_in_tool.to(obs).unsqueeze(0)
        offset, in_tool_q = hand_in_tool[:, :3], rot.normalize(hand_in_tool[:, 3:])
        hand_p, hand_q = tool_p + rot.quat_apply(tool_q, offset), rot.quat_mul(tool_q, in_tool_q)

        # Where the hand frame closes, on its x: back along the fingers by finger_shift, the object nearer their roots.
        aim_p = grasp_p + rot.quat_apply(grasp_q, obs.new_tensor([[0.0, self.grasp_shift, -self.finger_shift]]))
        grasp_inv = rot.quat_conj(grasp_q)
        hand_in_grasp = rot.quat_apply(grasp_inv, hand_p - aim_p)
        off_axis = torch.linalg.vector_norm(hand_in_grasp[:, 1:], dim=1) / self.position_tolerance
        turned = rot.quat_angle(rot.quat_mul(grasp_inv, hand_q)) / self.rotation_tolerance
        misalignment = torch.maximum(off_axis, turned)
        phase = self._phase(hand_in_grasp, misalignment, synergies)
        depth = ((1.0 + self.funnel_width - misalignment) / self.funnel_width).clamp(0.0, 1.0)
        goal_p, goal_q = self._hand_goal(phase, depth, hand_p, aim_p, grasp_p, grasp_q, target.to(obs))

        # Tool goal: the hand goal composed with the inverse of the fixed hand frame in the tool frame.
        tool_goal_q = rot.quat_mul(goal_q, rot.quat_conj(in_tool_q))
        tool_inv = rot.quat_conj(tool_q)
        dp = rot.quat_apply(tool_inv, goal_p - rot.quat_apply(tool_goal_q, offset) - tool_p)
        dr = rot.euler_xyz(rot.quat_mul(tool_inv, tool_goal_q))
        arm = (self.gain * torch.cat([dp / translation_step, dr / rotation_step], dim=1).float()).clamp(-1.0, 1.0)
        arm[phase == CLOSE] = 0.0  # hold still while the fingers close
        arm[phase == CARRY] *= self.carry_speed
        preshaping = (phase == APPROACH).unsqueeze(1) & (synergies < obs.new_tensor(self.preshape))
        close = ((phase != APPROACH).unsqueeze(1) | preshaping).float()
        return torch.cat([arm, close], dim=1)

    def _phase(self, hand_in_grasp: torch.Tensor, misalignment: torch.Tensor, synergies: torch.Tensor) -> torch.Tensor:
        """APPROACH, CLOSE or CARRY per world, from the hand frame in the grasp frame, its misalignment (in
        tolerances) and the synergy means."""
        phase = torch.full_like(misalignment, APPROACH, dtype=torch.int64)
        grasp_point = hand_in_grasp.new_tensor([-self.grasp_standoff, 0.0, 0.0])
        off_grasp_point = torch.linalg.vector_norm(hand_in_grasp - grasp_point, dim=1)
        ready = (off_grasp_point < self.close_tolerance) & (misalignment <= 1.0)
        phase[ready | (synergies[:, 0] > self.closing_flexion)] = CLOSE
        phase[(synergies[:, 0] >= self.closed_flexion) & (synergies[:, 1] >= self.settled_flexion)] = CARRY
        return phase

    def _hand_goal(self, phase: torch.Tensor, depth: torch.Tensor, hand_p: torch.Tensor, aim_p: torch.Tensor,
                   grasp_p: torch.Tensor, grasp_q: torch.Tensor, target: torch.Tensor) -> tuple:  # fmt: skip
        """Hand frame goal (p, q xyzw): on the x axis (the palm normal) through ``aim_p`` with the grasp frame's
        orientation, from the pre-grasp point (depth 0) to the grasp point (depth 1); carrying, where the
        grasp frame reaches the target (the object may sit off the hand frame after the giver let go)."""
        normal = rot.quat_apply(grasp_q, grasp_q.new_tensor([[1.0, 0.0, 0.0]]))
        behind = self.grasp_standoff + (1.0 - depth) * (self.pre_grasp_distance - self.grasp_standoff)
        carry = (phase == CARRY).unsqueeze(1)
        goal_p = torch.where(carry, target[:, :3] + hand_p - grasp_p, aim_p - behind.unsqueeze(1) * normal)
        goal_q = torch.where(carry, rot.normalize(target[:, 3:]), grasp_q)
        return goal_p, goal_q


def receiver_from_config(cfg: DictConfig) -> ScriptedReceiver:
    """The scripted receiver of a composed config's ``scripted`` group (unknown keys refused by name)."""
    return node_to(ScriptedReceiver, cfg.scripted)


def _pose_from_obs(obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """(positions (N, 3), unit quaternions (N, 4) xyzw) from observation columns (p, q wxyz)."""
    return obs[:, :3], rot.normalize(obs[:, [4, 5, 6, 3]])


class ScriptedPolicy:
    """The scripted receiver bound to one env, with its object's ``by_object`` values: ``policy(obs)`` gives
    actions from the policy observations."""

    def __init__(self, env, controller: ScriptedReceiver | None = None):
        self.controller = (controller or ScriptedReceiver()).for_object(env.cfg.object.name)
        views, task = env.task_views(), env.cfg.task
        # The hand frame is rigid in the tool frame: one world's offset serves all.
        self._hand_in_tool = _relative(views["tool"][0], views["hand"][0])
        self._target = views["target"]
        self._steps = {"translation_step": task.tool_translation_step, "rotation_step": task.tool_rotation_step}

    def __call__(self, obs: torch.Tensor) -> torch.Tensor:
        return self.controller.act(obs, self._hand_in_tool, self._target, **self._steps)


def scripted_labels(env, controller: ScriptedReceiver | None = None) -> Callable[[], torch.Tensor]:
    """The scripted receiver's actions for the current states of all worlds of ``env`` (a ``HandoverEnv``, or a
    ``MultiObjectEnv``: one :class:`ScriptedPolicy` per object's env), for
    :class:`~handover.runner.expert_ppo.ExpertGuidedPPO`. Like :mod:`handover.imitate`'s expert it sees the
    exact observations: under ``obs_noise`` it labels what a noise-free receiver would do."""
    from handover.task.multi_object import MultiObjectEnv

    envs = list(env.envs.values()) if isinstance(env, MultiObjectEnv) else [env]
    policies = [(object_env, ScriptedPolicy(object_env, controller)) for object_env in envs]
    return lambda: torch.cat([policy(object_env.exact_policy_observations()) for object_env, policy in policies])


def run_scripted(env, controller: ScriptedReceiver | None = None, on_step=None) -> dict[str, float]:
    """Run every world's first episode with the scripted receiver; returns outcome rates.

    ``on_step(dones)``, if given, is called after every env step (tests watch the env through it).
    """
    from handover.kernels import episode as ek

    n = env.num_envs
    obs = env.reset()["policy"]
    views = env.task_views()
    policy = ScriptedPolicy(env, controller)
    first = torch.zeros(n, dtype=torch.int32, device=obs.device)
    grasped = torch.zeros(n, dtype=torch.bool, device=obs.device)
    for _ in range(env.max_episode_length):
        out, _, dones, _ = env.step(policy(obs))
        if on_step is not None:
            on_step(dones)
        obs = out["policy"]
        outcome = views["outcome"]
        pending = first == 0
        grasped |= pending & ((outcome & ek.OUTCOME_GRASPED) != 0)
        ended = pending & (dones > 0)
        first[ended] = outcome[ended]
    rates = {
        "success": (first & ek.OUTCOME_SUCCESS) != 0,
        "grasp": grasped,
        "drop": (first & ek.OUTCOME_DROP) != 0,
        "timeout": (first & ek.OUTCOME_TIMEOUT) != 0,
        "other_fail": (first & (ek.OUTCOME_TOOL_LOW | ek.OUTCOME_TOOL_FAST | ek.OUTCOME_RECEIVER_GROUND
                                | ek.OUTCOME_OBJECT_LOST)) != 0,
        "nonfinite": (first & ek.OUTCOME_NONFINITE) != 0,
    }
    return {name: float(flag.float().mean()) for name, flag in rates.items()}


def _relative(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Pose b in frame a, both (p, q xyzw)."""
    a, b = a.double().unsqueeze(0), b.double().unsqueeze(0)
    a_inv = rot.quat_conj(rot.normalize(a[:, 3:]))
    p, q = rot.quat_apply(a_inv, b[:, :3] - a[:, :3]), rot.quat_mul(a_inv, rot.normalize(b[:, 3:]))
    return torch.cat([p, q], dim=1)[0]


def main(argv: list[str] | None = None) -> None:
    import warp as wp

    from handover.sim.config import compose_config
    from handover.task import make_env

    cfg = compose_config(sys.argv[1:] if argv is None else argv, "imitate")  # the expert's config
    if str(cfg.sim.device).startswith("cuda") and not wp.is_cuda_available():
        cfg.sim.device = "cpu"
    if cfg.num_envs is not None:
        cfg.sim.num_envs = cfg.num_envs
    env = make_env(cfg)
    rates = run_scripted(env, receiver_from_config(cfg))
    print(f"scripted receiver, {env.num_envs} worlds, object={cfg.object.name}, perturbation={cfg.perturbation.name}")
    for name, rate in rates.items():
        print(f"  {name:>10}: {100 * rate:5.1f} %")


if __name__ == "__main__":
    main()
