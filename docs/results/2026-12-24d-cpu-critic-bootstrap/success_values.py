"""The values critics give the states from which a success is reached, on the same rollouts (CPU).

``python docs/results/2026-12-24d-cpu-critic-bootstrap/success_values.py RUN/.hydra/config.yaml STEPS CKPT...``

Builds the env of the run's config (on the Warp CPU device, its world count), acts with the first checkpoint's
actor (actions sampled) for STEPS steps from the first reset, and prints, for each checkpoint's critic, its mean
value at the steps that end in a success, beside the reward of those steps, and elsewhere. Under
``task.success_counts_as_timeout=true`` a success is flagged as a time-out, so the successes are the time-outs
before ``task.episode_length``.
"""

import sys

import numpy as np
import torch
from omegaconf import OmegaConf
from rsl_rl.utils import resolve_callable

from handover.runner import acting_runner, settle_sim

config_file, steps, checkpoints = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
cfg = OmegaConf.load(config_file)
settle_sim(cfg)
torch.manual_seed(0)
env = resolve_callable(cfg.env_factory)(cfg)
runners = [acting_runner(cfg.agent, env, "cpu") for _ in checkpoints]
for runner, checkpoint in zip(runners, checkpoints, strict=True):
    runner.load(checkpoint)
policy = runners[0].get_inference_policy("cpu")

obs = env.get_observations()
values, rewards, dones, time_outs = [], [], [], []
with torch.inference_mode():
    for _ in range(steps):
        values.append(torch.stack([runner.alg.critic(obs).squeeze(-1) for runner in runners]))
        obs, reward, done, extras = env.step(policy(obs, stochastic_output=True))
        rewards.append(reward.clone()), dones.append(done.bool()), time_outs.append(extras["time_outs"].clone())
values = torch.stack(values).double().numpy()  # (steps, critics, worlds)
rewards, dones, time_outs = (torch.stack(x).numpy() for x in (rewards, dones, time_outs))

lengths = np.zeros(dones.shape, int)  # the episode's step count at each step
length = np.zeros(dones.shape[1], int)
for t in range(steps):
    length += 1
    lengths[t] = length
    length[dones[t]] = 0
success = dones & time_outs & (lengths < cfg.task.episode_length)
print(f"{steps} steps x {dones.shape[1]} worlds: {int(success.sum())} successes, reward at them "
      f"{rewards[success].mean():.1f} (the success bonus is {cfg.reward.success_bonus:g}); "
      f"gamma {cfg.agent.algorithm.gamma}")
for k, checkpoint in enumerate(checkpoints):
    value = values[:, k]
    print(f"{checkpoint}: value where a success follows {value[success].mean():.1f} (max {value[success].max():.1f}),"
          f" elsewhere {value[~success].mean():.1f}")
