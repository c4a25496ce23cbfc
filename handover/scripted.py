"""A hand-written receiver: ``python -m handover.scripted object=prism num_envs=64 [overrides]``.

It reads only the policy observations (tool and grasp frame poses in the receiver base frame) plus
two constants of the env (the hand frame in the tool frame, the target), and per world: moves the
hand frame to a pre-grasp pose behind the grasp frame along the palm normal with the grasp frame's
orientation, moves in, closes the three synergies, then carries the object to the target while
squeezing. It prints the outcome rates of each world's first episode. Overrides are Hydra overrides
of ``conf/train.yaml`` (``object=cylinder``, ``perturbation=moving_giver``, ``task.bank_size=512``).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np
import torch
from scipy.spatial.transform import Rotation

APPROACH, MOVE_IN, CLOSE, SETTLE, CARRY = range(5)


@dataclass(kw_only=True)
class ScriptedReceiver:
    """Gains and thresholds of the scripted controller (metres, radians, policy steps)."""

    pre_grasp_distance: float = 0.08
    """How far behind the grasp frame, along its x axis (the palm normal), the approach aims [m]."""
    grasp_standoff: float = 0.01
    """How far short of the grasp frame, along its x (the palm normal), the hand frame stops [m]: room for the
    fingers to close (1 cm past the grasp frame instead, most objects slipped out of the squeeze)."""
    position_tolerance: float = 0.01
    rotation_tolerance: float = 0.1
    move_in_tolerance: float = 0.006
    closed_flexion: float = 1.4
    """Mean angle [rad] of the first synergy's joints at which the hand counts as closed."""
    close_max_steps: int = 120
    settle_steps: int = 30
    """Steps to hold still after closing, while the giver lets go."""
    gain: float = 0.8
    """Fraction of the remaining pose error commanded per step."""
    carry_speed: float = 0.3
    """Action limit while carrying (of the full 0.02 m / 8.5 deg per step)."""
    preshape: tuple[float, float, float] = (1.0, 0.8, 0.8)
    """Synergy means [rad] the hand curls to while approaching: the fingers stay clear of the object."""

    def reset(self, num_envs: int, device) -> None:
        self.phase = torch.full((num_envs,), APPROACH, dtype=torch.long, device=device)
        self.timer = torch.zeros(num_envs, dtype=torch.long, device=device)

    def act(self, obs: torch.Tensor, hand_in_tool: torch.Tensor, target: torch.Tensor, *, translation_step: float,
            rotation_step: float) -> torch.Tensor:  # fmt: skip
        """Actions (N, 9) from the policy observations (N, 17); ``hand_in_tool``, ``target``: (p, q xyzw)."""
        tool_p, tool_r = _pose_from_obs(obs[:, 0:7])
        grasp_p, grasp_r = _pose_from_obs(obs[:, 7:14])
        target = target.cpu().double().numpy()
        offset = hand_in_tool[:3].cpu().numpy()
        in_tool_r = Rotation.from_quat(hand_in_tool[3:].cpu().numpy())
        hand_p, hand_r = tool_p + tool_r.apply(offset), tool_r * in_tool_r

        goal_p, goal_r = self._hand_goal(hand_p, grasp_p, grasp_r, target)
        error_p = torch.as_tensor(np.linalg.norm(goal_p - hand_p, axis=1), device=obs.device)
        error_r = torch.as_tensor((goal_r * hand_r.inv()).magnitude(), device=obs.device)
        self._advance(error_p, error_r, obs[:, 14])
        goal_p, goal_r = self._hand_goal(hand_p, grasp_p, grasp_r, target)

        # Tool goal: the hand goal composed with the inverse of the fixed hand frame in the tool frame.
        tool_goal_r = goal_r * in_tool_r.inv()
        dp = tool_r.inv().apply(goal_p - tool_goal_r.apply(offset) - tool_p)
        dr = (tool_r.inv() * tool_goal_r).as_euler("xyz")
        arm = torch.as_tensor(np.concatenate([dp / translation_step, dr / rotation_step], axis=1), device=obs.device)
        arm = (self.gain * arm.float()).clamp(-1.0, 1.0)
        arm[(self.phase == CLOSE) | (self.phase == SETTLE)] = 0.0  # hold still while the fingers close
        arm[self.phase == CARRY] *= self.carry_speed
        preshape = torch.tensor(self.preshape, device=obs.device)
        preshaping = (self.phase < CLOSE).unsqueeze(1) & (obs[:, 14:17] < preshape)
        close = ((self.phase >= CLOSE).unsqueeze(1) | preshaping).float()
        return torch.cat([arm, close], dim=1)

    def _hand_goal(self, hand_p: np.ndarray, grasp_p: np.ndarray, grasp_r: Rotation, target: np.ndarray) -> tuple:
        """Hand frame goal per phase: pre-grasp (behind the grasp frame along its x, the palm normal),
        the grasp frame, or, carrying, where the grasp frame reaches the target (the object may sit off
        the hand frame after the giver let go)."""
        phase = self.phase.cpu().numpy()
        normal = grasp_r.apply([1.0, 0.0, 0.0])
        goal_p = grasp_p - self.pre_grasp_distance * normal
        goal_q = grasp_r.as_quat()
        at_grasp = phase >= MOVE_IN
        goal_p[at_grasp] = (grasp_p - self.grasp_standoff * normal)[at_grasp]
        carry = phase == CARRY
        goal_p[carry] = target[carry, :3] + (hand_p - grasp_p)[carry]
        goal_q[carry] = target[carry, 3:]
        return goal_p, Rotation.from_quat(goal_q)

    def _advance(self, error_p: torch.Tensor, error_r: torch.Tensor, flexion: torch.Tensor) -> None:
        self.timer += 1
        phase = self.phase
        aligned = (error_p < self.position_tolerance) & (error_r < self.rotation_tolerance)
        step = ((phase == APPROACH) & aligned) | ((phase == MOVE_IN) & (error_p < self.move_in_tolerance))
        step |= (phase == CLOSE) & ((flexion >= self.closed_flexion) | (self.timer >= self.close_max_steps))
        step |= (phase == SETTLE) & (self.timer >= self.settle_steps)
        self.phase = torch.where(step, phase + 1, phase).clamp(max=CARRY)
        self.timer[step] = 0


def _pose_from_obs(obs: torch.Tensor) -> tuple:
    """(positions (N, 3), Rotation) from observation columns (p, q wxyz)."""
    values = obs.cpu().double().numpy()
    return values[:, :3].copy(), Rotation.from_quat(values[:, [4, 5, 6, 3]])


class ScriptedPolicy:
    """The scripted receiver bound to one env: ``policy(obs)`` gives actions from the policy observations,
    ``restart(dones)`` sends the worlds that just ended back to the approach phase."""

    def __init__(self, env, controller: ScriptedReceiver | None = None):
        self.controller = controller or ScriptedReceiver()
        views, task = env.task_views(), env.cfg.task
        # The hand frame is rigid in the tool frame: one world's offset serves all.
        self._hand_in_tool = _relative(views["tool"][0], views["hand"][0])
        self._target = views["target"]
        self._steps = {"translation_step": task.tool_translation_step, "rotation_step": task.tool_rotation_step}
        self.controller.reset(env.num_envs, env.device)

    def __call__(self, obs: torch.Tensor) -> torch.Tensor:
        return self.controller.act(obs, self._hand_in_tool, self._target, **self._steps)

    def restart(self, dones: torch.Tensor) -> None:
        self.controller.phase[dones > 0] = APPROACH
        self.controller.timer[dones > 0] = 0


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
        policy.restart(dones)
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
    ra, rb = Rotation.from_quat(a[3:].cpu().numpy()), Rotation.from_quat(b[3:].cpu().numpy())
    p = ra.inv().apply((b[:3] - a[:3]).cpu().numpy())
    return torch.tensor([*p, *(ra.inv() * rb).as_quat()], dtype=torch.float64)


def main(argv: list[str] | None = None) -> None:
    import warp as wp

    from handover.sim.config import compose_config
    from handover.task import make_env

    cfg = compose_config(sys.argv[1:] if argv is None else argv)
    if str(cfg.sim.device).startswith("cuda") and not wp.is_cuda_available():
        cfg.sim.device = "cpu"
    if cfg.num_envs is not None:
        cfg.sim.num_envs = cfg.num_envs
    env = make_env(cfg)
    rates = run_scripted(env)
    print(f"scripted receiver, {env.num_envs} worlds, object={cfg.object.name}, perturbation={cfg.perturbation.name}")
    for name, rate in rates.items():
        print(f"  {name:>10}: {100 * rate:5.1f} %")


if __name__ == "__main__":
    main()
