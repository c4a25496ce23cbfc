"""PPO with an expert beside it: ``python -m handover.train expert.coef=0.1 [expert.decay=0.99]``.

PPO from the imitation drifts away from it (docs/benchmarks.md, "PPO on all four objects at once"):
with a few thousand samples per iteration its updates are more noise than signal, and nothing pulls the
actor back to the handovers it started with. Rajeswaran et al. (2018, DAPG) keep a dexterous-hand policy
near its demonstrations by adding their log-likelihood to the policy-gradient loss with a weight that
decays over the iterations. Here the expert is the scripted receiver (:mod:`handover.scripted`), which
keeps no state and so can label any state: every state of every rollout gets its action (DAgger's
labels, Ross et al. 2011), and at every optimiser step of PPO's update the gradient of

    expert_weight * -mean(log pi(expert action | state))

over a random mini-batch of the rollout is added to PPO's own gradient of the actor's mean (the action std
is PPO's alone), ``expert_weight = coef * decay**k`` after ``k`` updates (counted on across a resume). The
log-likelihood, not a squared error, puts the term on PPO's scale: both are gradients of log pi, divided by
the same action std.
"""

from __future__ import annotations

from collections.abc import Callable

import torch
from rsl_rl.algorithms import PPO


def mean_parameters(model: torch.nn.Module) -> list[torch.nn.Parameter]:
    """The trainable parameters of a model's output (its mean), without its distribution's (the action std,
    RSL-RL's ``distribution.std_param``): what fitting the mean to targets may change."""
    return [p for name, p in model.named_parameters() if p.requires_grad and not name.startswith("distribution.")]


ExpertLabels = Callable[[], torch.Tensor]
"""The expert's actions (num_envs, num_actions) for the env's current states (before the step)."""


class ExpertGuidedPPO(PPO):
    """RSL-RL's PPO plus the expert term of the module doc. Set :attr:`expert` before the first rollout.

    Args:
        expert_coef: The expert term's weight at the first update (> 0).
        expert_decay: Its factor per update, in (0, 1]: 1 keeps it for the whole run.
        **kwargs: RSL-RL's PPO arguments. Not under torchrun: each rank would add its own expert gradient
            after the ranks' gradients were averaged, and their actors would part.
    """

    def __init__(self, *args, expert_coef: float, expert_decay: float = 1.0, **kwargs) -> None:
        if not expert_coef > 0:
            raise ValueError(f"expert.coef={expert_coef!r} must be > 0 (0: plain PPO, without this class)")
        if not 0 < expert_decay <= 1:
            raise ValueError(f"expert.decay={expert_decay!r} must be in (0, 1]")
        super().__init__(*args, **kwargs)
        if self.is_multi_gpu:
            raise ValueError("expert.coef > 0 is for one process: not under torchrun (WORLD_SIZE > 1)")
        self.expert_coef, self.expert_decay = float(expert_coef), float(expert_decay)
        self.expert: ExpertLabels | None = None
        self.expert_updates = 0
        self.expert_actions = torch.zeros_like(self.storage.actions)  # (steps, envs, actions), filled by act()
        self._expert_losses: list[torch.Tensor] = []
        self.optimizer.register_step_pre_hook(self._add_expert_gradient)

    @property
    def expert_weight(self) -> float:
        return self.expert_coef * self.expert_decay**self.expert_updates

    def act(self, obs):
        if self.expert is None:
            raise RuntimeError("ExpertGuidedPPO.expert is not set: assign the expert's labels before training")
        self.expert_actions[self.storage.step].copy_(self.expert())
        return super().act(obs)

    def update(self) -> tuple[dict[str, float], dict[str, float]]:
        weight = self.expert_weight
        self._expert_losses.clear()
        losses, stats = super().update()
        self.expert_updates += 1
        losses["expert"] = float(torch.stack(self._expert_losses).mean()) if self._expert_losses else 0.0
        stats["Expert/weight"] = weight
        return losses, stats

    def _add_expert_gradient(self, optimizer, args, kwargs) -> None:
        """Before each of PPO's optimiser steps: add the expert term's gradient (clipped to PPO's
        ``max_grad_norm``, as PPO's own) to the trainable parameters of the actor's mean; none while the actor
        is held (the runner's critic warm-up).

        The action std is left to PPO: the likelihood would pull it towards the actor's distance from the
        expert's actions, and in two CPU runs it did, from 0.05 to 0.077-0.081 where plain PPO's fell to
        0.045, the rollouts the noisier for it (docs/benchmarks.md, "The scripted receiver beside PPO")."""
        params = mean_parameters(self._raw_actor)
        if not params:
            return
        samples = self.storage.num_envs * self.storage.num_transitions_per_env
        batch = torch.randint(samples, (samples // self.num_mini_batches,), device=self.device)
        obs = self.storage.observations.flatten(0, 1)[batch]
        self.actor(obs, stochastic_output=True)
        nll = -self.actor.get_output_log_prob(self.expert_actions.flatten(0, 1)[batch]).mean()
        grads = torch.autograd.grad(self.expert_weight * nll, params, allow_unused=True)
        present = [(p, g) for p, g in zip(params, grads, strict=True) if g is not None]
        norm = torch.linalg.vector_norm(torch.stack([torch.linalg.vector_norm(g) for _, g in present]))
        scale = torch.clamp(self.max_grad_norm / (norm + 1e-6), max=1.0)
        for p, g in present:
            p.grad = g * scale if p.grad is None else p.grad + g * scale
        self._expert_losses.append(nll.detach())

    def save(self) -> dict:
        return {**super().save(), "expert_updates": self.expert_updates}

    def load(self, loaded_dict: dict, load_cfg: dict | None, strict: bool) -> bool:
        resumed = super().load(loaded_dict, load_cfg, strict)
        if resumed:  # a training's checkpoint, not a warm start: the weight decays on from where it was
            self.expert_updates = int(loaded_dict.get("expert_updates", 0))
        return resumed
