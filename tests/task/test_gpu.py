"""The env on CUDA: the single captured graph per step replays what eager stepping computes.

CUDA's floating-point atomics (the solver's and the contact sums') add in no fixed order, so two runs
differ in the last bits from the first step on. Whatever the giver's grip does to those bits grows
over the steps: on an H100 (2026-12-15) the grasp-frame quaternion of 2 of 64 worlds differed by
2.6e-4 within 30 steps while everything else agreed to 1e-4. The receiver's own state (tool pose,
finger synergies) follows the actions through stiff drives and stays tight; the grasp frame (the
held object) and the reward, which depends on it, get looser bounds; a missing or stale kernel in the
graph (actions, resets or contacts not applied) moves them by far more.
"""

from __future__ import annotations

import pytest
import torch

from ._helpers import env_cfg

pytestmark = pytest.mark.gpu
WORLDS = 64
RECEIVER_OBS = [*range(0, 7), *range(14, 17)]  # tool position, quaternion; synergy means
GRASP_FRAME_OBS = list(range(7, 14))  # the held object's grasp frame, position and quaternion


def test_captured_step_matches_eager_stepping_on_cuda(rng):
    from handover.task import make_env

    envs = []
    for graph in (True, False):
        cfg = env_cfg(num_envs=WORLDS, sim="gpu")
        cfg["sim"]["use_graph"] = graph
        envs.append(make_env(cfg))
    assert envs[0].device.startswith("cuda")
    assert envs[0].get_observations()["policy"].shape[1] == len(RECEIVER_OBS) + len(GRASP_FRAME_OBS)
    actions = torch.as_tensor(rng.uniform(-1.0, 1.0, (30, WORLDS, 9)), dtype=torch.float32, device=envs[0].device)
    for a in actions:
        (obs_g, rew_g, done_g, _), (obs_e, rew_e, done_e, _) = (env.step(a) for env in envs)
        obs_g, obs_e = obs_g["policy"], obs_e["policy"]
        torch.testing.assert_close(obs_g[:, RECEIVER_OBS], obs_e[:, RECEIVER_OBS], atol=1e-4, rtol=1e-4)
        torch.testing.assert_close(obs_g[:, GRASP_FRAME_OBS], obs_e[:, GRASP_FRAME_OBS], atol=5e-3, rtol=0)
        torch.testing.assert_close(rew_g, rew_e, atol=1e-2, rtol=1e-2)
        assert torch.equal(done_g, done_e)
    assert envs[0]._graph is not None and envs[1]._graph is None
