"""Warm-start the receiver from the scripted one: ``python -m handover.imitate [rounds=3] [steps_per_round=550]``.

Behaviour cloning of the scripted receiver (:mod:`handover.scripted`), with optional DAgger rounds (Ross,
Gordon and Bagnell, 2011). Every round resets all worlds and runs ``steps_per_round`` policy steps. In
round 0 the expert acts; in every later round the actor fitted so far acts, sampling its Gaussian (std
``agent.actor.distribution_cfg.init_std``, the noise PPO starts with), while the expert runs alongside
and labels every state the actor reaches with its own action. The expert keeps no state (its phase is
read from the observation), so its label of a state does not depend on who led there; on the prism three
rounds give 92.7 % total success on the CPU, behaviour cloning (one round) about 71 %
(docs/benchmarks.md), and three is the default. The expert always sees the exact policy values
(:meth:`~handover.task.env.HandoverEnv.exact_policy_observations`): under ``obs_noise`` the actor learns
from the noisy ones what a noise-free expert would do, instead of copying the expert's own noisy mistakes.
After each round:

- the actor's and critic's observation normalisers take in the round's observations;
- the actor's mean is fitted to every label so far (mean squared error, ``fit_steps`` Adam steps);
- the critic is fitted to the discounted returns (``agent.algorithm.gamma``) of the finished episodes of
  every round so far; an episode still running at the round's end has no return and is left out, and a
  time-out counts as an end (PPO bootstraps it; close enough for a start).

With ``objects=[prism,cylinder,...]`` every round runs one env of ``num_envs`` worlds per object (each
labelled by its own expert) and one actor is fitted to all their samples; it sees no object identity, so
it must find actions that serve every object from the 17 observations alone.

The run dir (Hydra's) gets ``imitation.pt``, an RSL-RL checkpoint from before any PPO iteration, and
``imitation.json`` (per round: who acted, samples, the rates of the episodes that ended in it, the fit
losses). ``python -m handover.evaluate checkpoint=<imitation.pt>`` evaluates the actor's mean;
``python -m handover.train resume=<imitation.pt>`` starts PPO from it at iteration 0 with the configured
optimiser (with ``critic_warmup_iterations`` and ``fixed_actor_normalizer``: docs/training.md). Train
and evaluate with the ``task`` and ``agent`` groups used here (observation groups, network sizes).
Nothing existing is overwritten.
"""

from __future__ import annotations

import json
import logging
from dataclasses import dataclass
from pathlib import Path

import hydra
import torch
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig
from tensordict import TensorDict

log = logging.getLogger(__name__)

IMITATION_FILES = ("imitation.pt", "imitation.json")


def discounted_returns(rewards: torch.Tensor, dones: torch.Tensor, gamma: float) -> tuple[torch.Tensor, torch.Tensor]:
    """Per step, the discounted return to the end of its episode, and whether that end lies in the rollout.

    Args:
        rewards: (T, N) rewards of steps 0..T-1 of N worlds.
        dones: (T, N) nonzero where a step ended its world's episode (the next step starts a new one).
        gamma: The discount factor.

    Returns:
        ``returns`` (T, N), ``r_t + gamma r_{t+1} + ...`` up to and including the episode's last step, and
        ``finished`` (T, N) bool: the episode of step t ended within the T steps (elsewhere ``returns`` is
        the truncated sum).
    """
    returns = torch.zeros_like(rewards)
    finished = torch.zeros_like(dones, dtype=torch.bool)
    ahead = torch.zeros_like(rewards[0])
    ends_ahead = torch.zeros_like(finished[0])
    for t in range(rewards.shape[0] - 1, -1, -1):
        done = dones[t] != 0
        ahead = rewards[t] + gamma * torch.where(done, 0.0, ahead)
        ends_ahead = done | ends_ahead
        returns[t], finished[t] = ahead, ends_ahead
    return returns, finished


@dataclass
class Rollout:
    """One round's data, flattened over (step, world)."""

    obs: TensorDict
    """Observation groups before each step."""
    labels: torch.Tensor
    """The expert's action in each observed state."""
    returns: torch.Tensor
    """The discounted return from each sample to its episode's end."""
    finished: torch.Tensor
    """Whether the sample's episode ended in the rollout (only those have a return)."""
    rates: dict[str, float | int]
    """Shares of the episodes that ended in the rollout, by ending, and (``episodes``) their number."""


def model_device(model: torch.nn.Module) -> torch.device:
    """The device of a model's parameters."""
    return next(model.parameters()).device


def collect(env, expert, actor, steps: int, gamma: float) -> Rollout:
    """Reset every world and run ``steps`` policy steps: ``actor`` (sampling) acts, or the expert if None."""
    from handover.kernels import episode as ek

    outcome = env.task_views()["outcome"]
    obs = env.reset()
    observed, labels, rewards, dones, ended = [], [], [], [], []
    with torch.no_grad():  # not inference_mode: the samples are fitted on later
        for _ in range(steps):
            label = expert(env.exact_policy_observations())  # under obs_noise the teacher sees true states
            action = label if actor is None else actor(obs.to(model_device(actor)), stochastic_output=True)
            observed.append(obs)
            labels.append(label)
            obs, reward, done, _ = env.step(action.to(env.device))
            rewards.append(reward)
            dones.append(done)
            ended.append(outcome[done > 0].clone())
    returns, finished = discounted_returns(torch.stack(rewards), torch.stack(dones), gamma)
    ended = torch.cat(ended)
    endings = {"success": ek.OUTCOME_SUCCESS, "drop": ek.OUTCOME_DROP, "timeout": ek.OUTCOME_TIMEOUT}
    rates = {name: float(((ended & int(bit)) != 0).float().mean()) if len(ended) else 0.0
             for name, bit in endings.items()}  # fmt: skip
    rates["episodes"] = len(ended)
    return Rollout(obs=torch.stack(observed).flatten(0, 1), labels=torch.stack(labels).flatten(0, 1),
                   returns=returns.flatten(), finished=finished.flatten(), rates=rates)  # fmt: skip


def merged(rollouts: list[Rollout]) -> Rollout:
    """The rollouts of several envs as one; its rates over all their episodes together."""
    episodes = sum(r.rates["episodes"] for r in rollouts)
    rates = {name: sum(r.rates[name] * r.rates["episodes"] for r in rollouts) / max(episodes, 1)
             for name in rollouts[0].rates if name != "episodes"}  # fmt: skip
    fields = ("obs", "labels", "returns", "finished")
    joined = {name: torch.cat([getattr(r, name) for r in rollouts]) for name in fields}
    return Rollout(**joined, rates={**rates, "episodes": episodes})


def fit(model: torch.nn.Module, obs: TensorDict, targets: torch.Tensor, *, steps: int, mini_batch_size: int,
        learning_rate: float, generator: torch.Generator) -> float:  # fmt: skip
    """Fit ``model(obs)`` (the actor's mean or the critic's value) to ``targets`` by mean squared error:
    ``steps`` Adam steps on mini-batches drawn at random; the mean loss of the last tenth of the steps.

    A fixed number of steps, not of passes over the data, keeps a round's cost the same on 64 CPU worlds
    and 4,096 GPU ones."""
    from handover.runner.expert_ppo import mean_parameters

    device = model_device(model)
    obs, targets = obs.to(device), targets.to(device).reshape(len(targets), -1)
    optimizer = torch.optim.Adam(mean_parameters(model), lr=learning_rate)
    losses = []
    for _ in range(steps):
        batch = torch.randint(len(targets), (mini_batch_size,), generator=generator).to(device)
        loss = torch.nn.functional.mse_loss(model(obs[batch]), targets[batch])
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        losses.append(loss.detach())
    return float(torch.stack(losses[-max(1, steps // 10):]).mean())


def run_imitation(cfg: DictConfig, run_dir: Path) -> dict:
    """The rounds of the module doc; writes ``imitation.pt`` and ``imitation.json``, returns the summary."""
    from handover.evaluate import write_new
    from handover.runner import acting_runner, seed_everything, settle_sim
    from handover.scripted import ScriptedPolicy, receiver_from_config
    from handover.sim.config import refuse_foreign_keys
    from handover.task import make_env
    from handover.task.multi_object import object_configs

    refuse_foreign_keys(cfg, "imitate")
    for key in ("rounds", "steps_per_round", "fit_steps", "mini_batch_size"):
        if int(cfg[key]) < 1:
            raise ValueError(f"{key}={cfg[key]} must be >= 1")
    existing = [name for name in IMITATION_FILES if (run_dir / name).exists()]
    if existing:
        raise FileExistsError(f"{run_dir} already holds {', '.join(existing)}; imitate into a new directory")
    settle_sim(cfg)
    seed_everything(cfg.seed)
    envs = {name: make_env(object_cfg) for name, object_cfg in object_configs(cfg).items()}
    env = next(iter(envs.values()))  # all objects share observations and actions: one actor for all
    device = cfg.device or str(env.device)
    runner = acting_runner(cfg.agent, env, device)
    actor, critic = runner.alg.get_policy(), runner.alg._raw_critic
    receiver = receiver_from_config(cfg)
    experts = {name: ScriptedPolicy(object_env, receiver) for name, object_env in envs.items()}
    generator = torch.Generator().manual_seed(int(cfg.seed))
    gamma = float(cfg.agent.algorithm.gamma)
    fitting = {"steps": int(cfg.fit_steps), "mini_batch_size": int(cfg.mini_batch_size),
               "learning_rate": float(cfg.learning_rate), "generator": generator}  # fmt: skip
    rollouts, rounds = [], []
    for k in range(int(cfg.rounds)):
        actor.eval()
        by_object = {name: collect(envs[name], experts[name], None if k == 0 else actor, int(cfg.steps_per_round),
                                   gamma) for name in envs}  # fmt: skip
        rollout = merged(list(by_object.values()))
        rollouts.append(rollout)
        actor.train()
        critic.train()
        actor.update_normalization(rollout.obs.to(device))
        critic.update_normalization(rollout.obs.to(device))
        obs = torch.cat([r.obs for r in rollouts])
        finished = torch.cat([r.finished for r in rollouts])
        returns = torch.cat([r.returns for r in rollouts])
        actor_loss = fit(actor, obs, torch.cat([r.labels for r in rollouts]), **fitting)
        critic_loss = fit(critic, obs[finished], returns[finished], **fitting) if finished.any() else None
        rounds.append({"round": k, "acting": "scripted" if k == 0 else "actor", "samples": len(rollout.labels),
                       **rollout.rates, "by_object": {name: r.rates for name, r in by_object.items()},
                       "actor_loss": actor_loss, "critic_loss": critic_loss})  # fmt: skip
        for name, part in by_object.items():
            log.info("round %d (%s acting), %s: success %.3f drop %.3f of %d episodes", k, rounds[-1]["acting"],
                     name, part.rates["success"], part.rates["drop"], part.rates["episodes"])  # fmt: skip
        log.info("round %d: %d samples; loss actor %.4g critic %s", k, len(rollout.labels), actor_loss, critic_loss)
    run_dir.mkdir(parents=True, exist_ok=True)
    runner.save(str(run_dir / "imitation.pt"))
    summary = {"rounds": rounds, "gamma": gamma, "init_std": float(cfg.agent.actor.distribution_cfg.init_std),
               "worlds": env.num_envs, "objects": list(envs), "steps_per_round": int(cfg.steps_per_round)}  # fmt: skip
    write_new(run_dir / "imitation.json", json.dumps(summary, indent=2))
    return summary


@hydra.main(version_base="1.3", config_path="../conf", config_name="imitate")
def main(cfg: DictConfig) -> None:
    run_imitation(cfg, Path(HydraConfig.get().runtime.output_dir))


if __name__ == "__main__":
    main()
