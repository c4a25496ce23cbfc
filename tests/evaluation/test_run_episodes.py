"""``handover.evaluation.run_episodes`` on the real env (CPU): a restarted env runs its seed's episodes again."""

import pytest

from handover.evaluation import Thresholds, run_episodes
from handover.scripted import ScriptedPolicy, receiver_from_config
from handover.sim.config import compose_config
from handover.task import make_env

SMALL = ["sim=cpu", "sim.num_envs=2", "task.episode_length=30", "task.bank_size=64"]
"""2 worlds, 30-step episodes (all time out; their returns depend on the giver pose drawn)."""


def scripted_records(env, cfg, episodes: int = 3):
    policy = ScriptedPolicy(env, receiver_from_config(cfg))
    return run_episodes(env, lambda obs: policy(obs["policy"]), episodes, Thresholds(), gamma=0.99)


@pytest.mark.slow
def test_a_restarted_env_runs_the_episodes_of_a_fresh_one():
    cfg = compose_config([*SMALL, "seed=1000"], "evaluate")
    env = make_env(cfg)
    first = scripted_records(env, cfg)
    again = scripted_records(env, cfg)  # the env has run 3 episodes and is in its fourth and fifth
    fresh = scripted_records(make_env(cfg), cfg)
    assert [(r.world, r.episode) for r in first] == [(0, 0), (0, 1), (1, 0)]
    assert again == first and fresh == first
    assert len({r.episode_return for r in first}) == 3, "each episode its own giver pose"
    other_seed = compose_config([*SMALL, "seed=1001"], "evaluate")
    assert scripted_records(make_env(other_seed), other_seed) != first
