"""Prototype, not an option of the env: the giver palm withdraws from the object after the grasp, through the
moving giver's per-step DLS IK (CPU without the CUDA graph, `sim.use_graph=false`: the patch runs in Python).

    python retract.py OBJECT DELAY SPEED DISTANCE [OVERRIDES...]   the scripted receiver's first episodes (192 worlds)

From the step a world's grasp holds, its giver palm target moves from the palm's pose then along the direction
from the object centre to the palm origin, after DELAY [s], at SPEED [m/s], up to DISTANCE [m] (0: no patch).
`eval_retract.py` evaluates a checkpoint with the same patch."""

import collections
import sys
from pathlib import Path

import torch
import warp as wp

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "2026-12-21-cpu-failures"))
from prototype import expert_env, first_episode_labels

from handover.scripted import ScriptedPolicy
from handover.task.env import HandoverEnv


def patch_giver_retraction(delay: float, speed: float, distance: float) -> None:
    """Wrap ``HandoverEnv._step_section`` so that the giver withdraws as the module docstring says."""
    step_section = HandoverEnv._step_section
    retreat = {}  # per env: time since the grasp [s], palm pose at the grasp, direction

    def withdrawing_step_section(env) -> None:
        n, bodies, views = env.num_envs, env.scene.torch_views(), env.task_views()
        palm = bodies["body_q"][:, env.scene.giver.palm_body]
        state = retreat.setdefault(id(env), {"t": torch.zeros(n), "start": palm.clone(), "dir": torch.zeros(n, 3)})
        state["t"][env.episode_length_buf <= 1] = 0.0  # a new episode
        grasped = views["grasped"].bool()
        now = grasped & (state["t"] == 0)
        if now.any():
            away = palm[now, :3] - bodies["body_q"][now, env.scene.object_body, :3]
            state["dir"][now] = away / away.norm(dim=1, keepdim=True)
            state["start"][now] = palm[now]
        state["t"][grasped] += env.cfg.sim.control_dt
        s = ((state["t"] - delay).clamp(min=0) * speed).clamp(max=distance)
        if grasped.any():
            target = wp.to_torch(env._giver.target)
            target[:] = palm  # the others hold where they are
            target[grasped] = state["start"][grasped]
            target[grasped, :3] += state["dir"][grasped] * s[grasped, None]
            env._arm_ik(env._giver_arm, env._giver.target, env._giver.jacobian)
        step_section(env)

    HandoverEnv._step_section = withdrawing_step_section


if __name__ == "__main__":
    name, delay, speed, distance = sys.argv[1], *map(float, sys.argv[2:5])
    if distance > 0:
        patch_giver_retraction(delay, speed, distance)
    _, env, receiver = expert_env(name, sys.argv[5:], worlds=192)
    labels = first_episode_labels(env, ScriptedPolicy(env, receiver))
    print(sys.argv[1:], dict(sorted(collections.Counter(labels).items())), flush=True)
