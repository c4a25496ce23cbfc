"""What the prototypes beside it share: the expert's env, a changed carry target, and how each world's first
episode ended with the time-outs after the grasp split by where they ended."""

import collections

import torch

from handover import scripted
from handover.kernels import episode as ek
from handover.sim.config import compose_config
from handover.task import make_env


def expert_env(object_name: str, overrides: list[str], worlds: int):
    """(config, env, scripted receiver) of the four-object imitation's expert (``scripted.grasp_shift=0.02``)."""
    cfg = compose_config(["sim=cpu", f"object={object_name}", "scripted.grasp_shift=0.02", *overrides], "imitate")
    cfg.sim.num_envs = worlds
    env = make_env(cfg)
    return cfg, env, scripted.receiver_from_config(cfg)


def carry_to(change) -> None:
    """Make every scripted receiver carry to ``change(target, grasp_q)`` instead of the target (float64 (N, 7)
    copies, p and q xyzw, in the receiver base frame), by wrapping ``ScriptedReceiver._hand_goal``, which no
    config does (the target only matters while carrying)."""
    hand_goal = scripted.ScriptedReceiver._hand_goal

    def changed_hand_goal(self, phase, depth, hand_p, aim_p, grasp_p, grasp_q, target):
        target = change(target.clone().double(), grasp_q)
        return hand_goal(self, phase, depth, hand_p, aim_p, grasp_p, grasp_q, target)

    scripted.ScriptedReceiver._hand_goal = changed_hand_goal


def record_phases() -> dict:
    """Make every scripted receiver keep its last step's phases (APPROACH, CLOSE, CARRY per world) under
    ``"last"`` of the returned dict, by wrapping ``ScriptedReceiver._phase``."""
    phases = {}
    phase_of = scripted.ScriptedReceiver._phase

    def phase_kept(self, *args):
        phases["last"] = phase_of(self, *args)
        return phases["last"]

    scripted.ScriptedReceiver._phase = phase_kept
    return phases


def first_episode_endings(env, policy) -> collections.Counter:
    """Run ``policy`` (observations -> actions) in ``env`` until every world's first episode ended; the count
    of each ending."""
    return collections.Counter(first_episode_labels(env, policy))


def first_episode_labels(env, policy) -> list[str]:
    """Run ``policy`` (observations -> actions) in ``env`` until every world's first episode ended; each world's
    ending."""
    views, bodies = env.task_views(), env.scene.torch_views()
    obs = env.reset()["policy"]
    first = torch.zeros(env.num_envs, dtype=torch.int32)
    last = {}  # per world, its first episode's last step before the ending: (target distance, giver force, grasped)
    for _ in range(env.max_episode_length):
        out, _, dones, _ = env.step(policy(obs))
        obs = out["policy"]
        pending = first == 0
        for w in torch.nonzero(pending & (dones == 0)).flatten().tolist():  # an ending step shows the reset state
            last[w] = (float(views["target_distance"][w, 1]), float(bodies["giver_object_force"][w]),
                       bool(views["grasped"][w]))  # fmt: skip
        ended = pending & (dones > 0)
        first[ended] = views["outcome"][ended].to(first.dtype)
    labels = []
    for w in range(env.num_envs):
        bits, (distance, force, grasped) = int(first[w]), last[w]
        if bits & ek.OUTCOME_SUCCESS:
            labels.append("success")
        elif bits & ek.OUTCOME_TIMEOUT and not grasped:
            labels.append("timeout not grasped")
        elif bits & ek.OUTCOME_TIMEOUT:
            at_target = distance < env.cfg.task.success_distance and force > 0
            labels.append("timeout at target, giver touching" if at_target else "timeout short of target")
        elif bits & ek.OUTCOME_DROP:
            labels.append("drop after grasp" if grasped else "drop")
        else:
            labels.append("other")
    return labels
