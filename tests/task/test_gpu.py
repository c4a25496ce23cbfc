"""The env on CUDA: the single captured graph per step replays what eager stepping computes."""

from __future__ import annotations

import pytest
import torch

from ._helpers import env_cfg

pytestmark = pytest.mark.gpu
WORLDS = 64


def test_captured_step_matches_eager_stepping_on_cuda(rng):
    from handover.task import make_env

    envs = []
    for graph in (True, False):
        cfg = env_cfg(num_envs=WORLDS, sim="gpu")
        cfg["sim"]["use_graph"] = graph
        envs.append(make_env(cfg))
    assert envs[0].device.startswith("cuda")
    actions = torch.as_tensor(rng.uniform(-1.0, 1.0, (30, WORLDS, 9)), dtype=torch.float32, device=envs[0].device)
    for a in actions:
        (obs_g, rew_g, done_g, _), (obs_e, rew_e, done_e, _) = (env.step(a) for env in envs)
        # Contact forces are summed with atomics, so the two runs may differ in the last bits.
        torch.testing.assert_close(obs_g["policy"], obs_e["policy"], atol=1e-4, rtol=1e-4)
        torch.testing.assert_close(rew_g, rew_e, atol=1e-3, rtol=1e-3)
        assert torch.equal(done_g, done_e)
    assert envs[0]._graph is not None and envs[1]._graph is None
