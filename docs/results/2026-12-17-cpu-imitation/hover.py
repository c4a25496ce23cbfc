"""Where grasped episodes that time out spend their steps (docs/benchmarks.md, "PPO from the imitation").

From the repository root: ``PYTHONPATH=. python docs/results/2026-12-17-cpu-imitation/hover.py CHECKPOINT [WORLDS]``.
Runs each CPU world's first episode with the checkpoint's mean action (the prism, no perturbation,
``task.success_counts_as_timeout=true`` as in the runs) and prints, per episode that was grasped and timed
out: its post-grasp steps, those within the success distance (5 cm, translation) and those with the giver
still touching the object; the grasp frame's translation from the target at its closest and at the end;
and the reward's dual-quaternion distance d (and its rotation part 2 sin(theta/4)) at the end and at its
minimum, with the translation at that minimum.
"""

import sys

import numpy as np
import torch
from omegaconf import OmegaConf

from handover.kernels import episode as ek
from handover.runner import acting_runner
from handover.task import make_env
from tests.task._helpers import env_cfg

checkpoint, worlds = sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 16
env = make_env(env_cfg(num_envs=worlds, success_counts_as_timeout=True))
runner = acting_runner(OmegaConf.load("conf/agent/default.yaml"), env, "cpu")
runner.load(checkpoint)
policy = runner.get_inference_policy("cpu")
views, contacts = env.task_views(), env.scene.torch_views()

obs = env.reset()
grasped, distance, giver_force = [], [], []  # per step: (worlds,), (worlds, 3) = (d, translation, rotation), (worlds,)
end, outcome = np.full(worlds, -1), np.zeros(worlds, dtype=int)
for step in range(env.max_episode_length):
    with torch.no_grad():
        obs, _, dones, _ = env.step(policy(obs))
    grasped.append(views["grasped"].numpy() > 0)
    distance.append(views["target_distance"].numpy().copy())
    giver_force.append(contacts["giver_object_force"].numpy().copy())
    first_end = dones.numpy().astype(bool) & (end < 0)
    end[first_end], outcome[first_end] = step, views["outcome"].numpy()[first_end]
grasped, distance, giver_force = np.array(grasped), np.array(distance), np.array(giver_force)

timed_out_grasped = int(ek.OUTCOME_TIMEOUT) | int(ek.OUTCOME_GRASPED)
for w in np.flatnonzero((end >= 0) & (outcome & timed_out_grasped == timed_out_grasped)
                        & (outcome & int(ek.OUTCOME_SUCCESS) == 0)):  # fmt: skip
    post = grasped[: end[w] + 1, w]
    d, translation, rotation = (distance[: end[w] + 1, w, k][post] for k in range(3))
    near, touching = translation < env.cfg.task.success_distance, giver_force[: end[w] + 1, w][post] > 0
    best = d.argmin()
    print(f"world {w:2d}: {post.sum():3d} post-grasp steps, {near.sum():3d} within reach, {(near & touching).sum():3d}"
          f" of those touched by the giver | translation min {translation.min():.3f} end {translation[-1]:.3f} m"
          f" | d end {d[-1]:.3f} (rotation {rotation[-1]:.3f}), min {d[best]:.3f} at {translation[best]:.3f} m")
