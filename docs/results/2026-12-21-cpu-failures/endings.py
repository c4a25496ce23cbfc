"""How each world's first episode ended, the time-outs after the grasp split by where they ended (imported by
the prototypes beside it)."""

import collections

import torch

from handover.kernels import episode as ek


def first_episode_endings(env, policy) -> collections.Counter:
    """Run ``policy`` (observations -> actions) in ``env`` until every world's first episode ended."""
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
    endings = collections.Counter()
    for w in range(env.num_envs):
        bits, (distance, force, grasped) = int(first[w]), last[w]
        if bits & ek.OUTCOME_SUCCESS:
            endings["success"] += 1
        elif bits & ek.OUTCOME_TIMEOUT and not grasped:
            endings["timeout not grasped"] += 1
        elif bits & ek.OUTCOME_TIMEOUT:
            at_target = distance < env.cfg.task.success_distance and force > 0
            endings["timeout at target, giver touching" if at_target else "timeout short of target"] += 1
        elif bits & ek.OUTCOME_DROP:
            endings["drop after grasp" if grasped else "drop"] += 1
        else:
            endings["other"] += 1
    return endings
