"""ExpertGuidedPPO (``expert.coef``): its gradient is the weighted log-likelihood of the expert's actions,
added to PPO's; it pulls the actor to the expert where plain PPO does not; its weight decays and survives a
resume; bad settings are refused by name."""

from __future__ import annotations

import pytest
import torch

from handover.runner import HandoverRunner, runner_config
from handover.runner.config import EXPERT_GUIDED_PPO
from handover.runner.expert_ppo import ExpertGuidedPPO

from ._helpers import TINY, compose_train
from .fake_env import make_env


def expert_target(env) -> torch.Tensor:
    """A fixed action for every world, far from a fresh actor's mean (about 0)."""
    return torch.linspace(-0.8, 0.8, env.num_actions).expand(env.num_envs, -1).clone()


def build(tmp_path, *overrides: str) -> HandoverRunner:
    cfg = compose_train(*TINY, *overrides)
    env = make_env(cfg)
    train_cfg = runner_config(cfg, env_steps_per_iteration=env.num_envs * cfg.agent.num_steps_per_env,
                              metrics_file="metrics.mcap")  # fmt: skip
    torch.manual_seed(0)  # the same actor in every runner
    runner = HandoverRunner(env, train_cfg, tmp_path / "run", "cpu")
    if isinstance(runner.alg, ExpertGuidedPPO):
        runner.alg.expert = lambda: expert_target(env)
    return runner


def expert_error(runner: HandoverRunner) -> float:
    """Mean squared distance of the actor's mean from the expert's action over one batch of observations."""
    obs = runner.env.get_observations()
    with torch.no_grad():
        return float(((runner.alg.get_policy()(obs) - expert_target(runner.env)) ** 2).mean())


def test_expert_coef_selects_the_guided_ppo_and_zero_keeps_rsl_rls():
    algorithm = runner_config(compose_train(*TINY, "expert.coef=0.5", "expert.decay=0.9"), env_steps_per_iteration=16,
                              metrics_file="m.mcap")["algorithm"]  # fmt: skip
    assert algorithm["class_name"] == EXPERT_GUIDED_PPO
    assert (algorithm["expert_coef"], algorithm["expert_decay"]) == (0.5, 0.9)
    plain = runner_config(compose_train(*TINY), env_steps_per_iteration=16, metrics_file="m.mcap")["algorithm"]
    assert plain["class_name"] == "PPO" and "expert_coef" not in plain


def test_expert_gradient_is_the_weighted_log_likelihood_gradient(tmp_path):
    """After a rollout, the hook adds exactly weight * grad(-mean log pi(expert action)) over its mini-batch
    (recomputed here in float64 from the same draw) to the gradients of the actor's mean, and nothing to its
    std's or the critic's."""
    runner = build(tmp_path, "expert.coef=0.003", "expert.decay=0.5", "agent.algorithm.num_mini_batches=2")
    alg = runner.alg
    alg.expert_updates = 1  # weight 0.0015: far below clipping
    obs = runner.env.get_observations()
    with torch.inference_mode():
        for _ in range(alg.storage.num_transitions_per_env):
            obs, rewards, dones, extras = runner.env.step(alg.act(obs))
            alg.process_env_step(obs, rewards, dones, extras)
    actor = alg.get_policy()
    alg.optimizer.zero_grad(set_to_none=True)
    torch.manual_seed(7)
    alg._add_expert_gradient(alg.optimizer, (), {})
    got = {name: torch.zeros_like(p) if p.grad is None else p.grad.clone() for name, p in actor.named_parameters()}
    assert all(p.grad is None for p in alg.critic.parameters())

    torch.manual_seed(7)
    samples = alg.storage.num_envs * alg.storage.num_transitions_per_env
    batch = torch.randint(samples, (samples // 2,))
    reference = actor.double()
    mean = reference(alg.storage.observations.flatten(0, 1)[batch].to(torch.float64))
    std = reference.distribution.std_param
    labels = alg.expert_actions.flatten(0, 1)[batch].double()
    nll = -torch.distributions.Normal(mean, std).log_prob(labels).sum(-1).mean()
    mean_params = {name: p for name, p in reference.named_parameters() if not name.startswith("distribution.")}
    expected = torch.autograd.grad(0.0015 * nll, list(mean_params.values()))
    for name, want in zip(mean_params, expected, strict=True):
        torch.testing.assert_close(got.pop(name).double(), want, rtol=1e-4, atol=1e-9, msg=name)
    assert list(got) == ["distribution.std_param"] and not got["distribution.std_param"].any(), "the std is PPO's alone"


def test_expert_pulls_the_actor_where_plain_ppo_does_not(tmp_path):
    guided, plain = build(tmp_path / "g", "expert.coef=1.0"), build(tmp_path / "p")
    start = expert_error(guided)
    assert start == pytest.approx(expert_error(plain)), "both start from the same seeded actor"
    guided.learn(10)
    plain.learn(10)
    assert expert_error(guided) < 0.2 * start
    assert expert_error(plain) > 0.5 * start


def test_expert_weight_decays_and_resumes_where_it_was(tmp_path):
    runner = build(tmp_path / "a", "expert.coef=0.2", "expert.decay=0.5", "save_interval=1")
    runner.learn(3)
    assert runner.alg.expert_updates == 3 and runner.alg.expert_weight == pytest.approx(0.025)
    resumed = build(tmp_path / "b", "expert.coef=0.2", "expert.decay=0.5")
    resumed.load(str(tmp_path / "a" / "run" / "model_2.pt"))
    assert resumed.alg.expert_updates == 3


def test_held_actor_gets_no_expert_gradient(tmp_path):
    runner = build(tmp_path, "expert.coef=1.0")
    runner.critic_warmup_iterations = 2
    before = {name: p.detach().clone() for name, p in runner.alg.get_policy().named_parameters()}
    runner.learn(2)
    for name, p in runner.alg.get_policy().named_parameters():
        assert torch.equal(p, before[name]), f"{name} moved while the actor was held"


@pytest.mark.parametrize(("overrides", "message"), [
    (["expert.coef=-0.1"], r"expert.coef=-0.1 must be > 0"),
    (["expert.coef=0.1", "expert.decay=0"], r"expert.decay=0.0 must be in \(0, 1\]"),
    (["expert.coef=0.1", "expert.decay=1.5"], r"expert.decay=1.5 must be in \(0, 1\]"),
])  # fmt: skip
def test_bad_expert_settings_are_refused(tmp_path, overrides, message):
    with pytest.raises(ValueError, match=message):
        build(tmp_path, *overrides)


def test_expert_refuses_another_algorithm_and_a_missing_expert(tmp_path):
    with pytest.raises(ValueError, match=r"guides RSL-RL's PPO, not agent.algorithm.class_name=Distillation"):
        runner_config(compose_train(*TINY, "expert.coef=0.1", "agent.algorithm.class_name=Distillation"),
                      env_steps_per_iteration=16, metrics_file="m.mcap")  # fmt: skip
    runner = build(tmp_path, "expert.coef=0.1")
    runner.alg.expert = None
    with pytest.raises(RuntimeError, match=r"ExpertGuidedPPO\.expert is not set"):
        runner.learn(1)


def test_expert_is_refused_under_torchrun(tmp_path):
    runner = build(tmp_path, "expert.coef=0.1")
    alg = runner.alg
    with pytest.raises(ValueError, match="not under torchrun"):
        ExpertGuidedPPO(alg.actor, alg.critic, alg.storage, expert_coef=0.1,
                        multi_gpu_cfg={"global_rank": 0, "local_rank": 0, "world_size": 2})  # fmt: skip
