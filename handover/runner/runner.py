"""RSL-RL 6.1.0's ``OnPolicyRunner`` with safe checkpoints, a time budget and one console line per iteration."""

from __future__ import annotations

import contextlib
import datetime
import io
import logging
import math
import os
import statistics
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import torch
import torch.distributed as dist
from rsl_rl.env import VecEnv
from rsl_rl.modules import EmpiricalNormalization
from rsl_rl.runners import OnPolicyRunner
from rsl_rl.utils.logger import Logger

from handover.logging.metrics_writer import env_steps_by
from handover.runner.checkpoints import (
    check_state_shapes,
    checkpoint_name,
    read_checkpoint,
    rng_state,
    set_rng_state,
    write_checkpoint,
)
from handover.runner.config import runner_config
from handover.runner.distributed import Rank, broadcast_flag

log = logging.getLogger(__name__)

EVAL_TAG = "Eval"
"""Tag prefix (metrics channel) of the evaluations of the checkpoints (``evaluator``)."""

VALUE_FIT_TAG = "Value"
"""Metrics channel of how well the critic's values fit each rollout's return targets (:func:`explained_variance`)."""

POLICY_UPDATE_TAG = "Update"
"""Metrics channel of what each update did to the actor on the rollout it learned from (:func:`policy_update_stats`)."""

SUCCESS_LOG_KEY = "/episode/success"
"""The env's ``extras["log"]`` key shown as "success" in the progress line (success rate of ended episodes)."""


ENV_STEP_COUNT_KEYS = ("env_steps_per_iteration", "resumed_iteration", "resumed_env_steps")
"""The keys of ``train_cfg["logger"]`` that count env steps (:func:`handover.logging.metrics_writer.env_steps_by`)."""


def env_steps_at(train_cfg: dict, iteration: int) -> int:
    """Env steps collected by the end of ``iteration``, counted as the metrics writer counts them."""
    return env_steps_by(iteration, **{key: train_cfg["logger"][key] for key in ENV_STEP_COUNT_KEYS})


def explained_variance(values: torch.Tensor, returns: torch.Tensor) -> float:
    """``1 - Var(returns - values) / Var(returns)`` over a rollout, in float64: the share of the return targets'
    variance that the critic's values account for (1: all of it, 0: no more than their mean, below 0: less).
    A constant offset does not count against it. NaN when the returns do not vary."""
    returns, values = returns.double(), values.double()
    spread = returns.var()
    return float(1 - (returns - values).var() / spread) if spread > 0 else math.nan


def policy_update_stats(
    new_log_prob: torch.Tensor, old_log_prob: torch.Tensor, advantages: torch.Tensor, clip_param: float
) -> dict[str, float]:
    """What an update did to the actor on the rollout it learned from, in float64. With ``r = pi_new(a|s) /
    pi_old(a|s)`` for each of the rollout's actions and ``A`` its advantage standardised over the rollout:

    - ``surrogate_gain``: mean(A (r - 1)), the rise of the unclipped objective (> 0: towards the advantages).
    - ``clipped_surrogate_gain``: mean(min(A r, A clip(r, 1 - clip_param, 1 + clip_param)) - A), the rise of
      the clipped objective PPO maximises. It is below ``surrogate_gain`` by what the clip takes from ratios
      outside its range, so a policy that only moves at random loses here and not above.
    - ``clip_fraction``: the share of actions with |r - 1| > clip_param (CleanRL's ``clipfrac``).
    - ``approx_kl``: mean((r - 1) - log r), an unbiased, never negative estimate of KL(pi_old || pi_new)
      (Schulman's k3, CleanRL's ``approx_kl``).
    """
    log_ratio = new_log_prob.double().flatten() - old_log_prob.double().flatten()
    ratio = log_ratio.exp()
    adv = advantages.double().flatten()
    adv = (adv - adv.mean()) / adv.std() if adv.numel() > 1 and adv.std() > 0 else adv - adv.mean()
    clipped = torch.minimum(adv * ratio, adv * ratio.clamp(1 - clip_param, 1 + clip_param))
    return {
        "surrogate_gain": float((adv * (ratio - 1)).mean()),
        "clipped_surrogate_gain": float((clipped - adv).mean()),
        "clip_fraction": float(((ratio - 1).abs() > clip_param).double().mean()),
        "approx_kl": float((ratio - 1 - log_ratio).mean()),
    }


class TimeBudgetExhausted(Exception):
    """Raised after logging (and saving) the iteration that passed the wall-clock budget, to leave RSL-RL's loop."""


class ProgressLogger(Logger):
    """RSL-RL's logger printing one line per iteration instead of its block, and checking the budget.

    The metrics that go to the log writer (MCAP) are unchanged. Under torchrun only rank 0 has a
    writer and prints; the budget is checked on every rank, by rank 0's clock.

    Args:
        deadline: ``time.monotonic()`` after which the run stops at the end of an iteration, or None.
        save_before_stop: Called on rank 0 when the budget stops the run, before RSL-RL's loop is left
            (which finishes the metrics file): writes that iteration's checkpoint.
        **kwargs: :class:`rsl_rl.utils.logger.Logger`'s arguments.
    """

    def __init__(self, *, deadline: float | None, save_before_stop: Callable[[], None], **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.deadline = deadline
        self.save_before_stop = save_before_stop
        self.is_distributed = kwargs["is_distributed"]  # Logger keeps only disable_logs

    def log(self, it: int, start_it: int, total_it: int, collect_time: float, learn_time: float, **kwargs: Any) -> None:
        success = self._mean_env_log(SUCCESS_LOG_KEY)  # before super() clears the env logs
        with contextlib.redirect_stdout(io.StringIO()):  # RSL-RL's 30-line block
            super().log(it, start_it, total_it, collect_time, learn_time, **kwargs)
        if self.writer is not None:
            self._print_progress(it, start_it, total_it, collect_time + learn_time, success)
        if it < total_it - 1 and self._budget_used_up():
            if self.writer is not None:
                self.save_before_stop()
            raise TimeBudgetExhausted(f"time budget used up after iteration {it}")

    def _print_progress(
        self, it: int, start_it: int, total_it: int, iteration_time: float, success: float | None
    ) -> None:
        collection_size = self.cfg["num_steps_per_env"] * self.num_envs * self.gpu_world_size
        returns = self.step_buffers.get("Training/mean_reward")
        eta = self.tot_time / (it + 1 - start_it) * (total_it - it - 1)
        if self.deadline is not None:
            eta = min(eta, max(self.deadline - time.monotonic(), 0.0))
        log.info(
            "it %d/%d | %d env steps | %.0f steps/s | return %s | success %s | ETA %s",
            it,
            total_it - 1,
            env_steps_at(self.cfg, it),
            collection_size / iteration_time,
            f"{statistics.mean(returns):.3g}" if returns else "-",
            f"{success:.3f}" if success is not None else "-",
            datetime.timedelta(seconds=round(eta)),
        )

    def _budget_used_up(self) -> bool:
        """Whether the deadline has passed; all ranks must stop after the same iteration, or they deadlock."""
        if self.deadline is None:
            return False
        used_up = time.monotonic() > self.deadline
        return broadcast_flag(used_up, self.device) if self.is_distributed else used_up

    def _mean_env_log(self, name: str) -> float | None:
        """Mean of this iteration's env log values of key ``name``, or None if the env logged none."""
        values = [
            torch.as_tensor(step_log[name], dtype=torch.float).flatten().cpu()
            for step_log in self.ep_extras
            if name in step_log
        ]
        return torch.cat(values).mean().item() if values else None


class HandoverRunner(OnPolicyRunner):
    """``OnPolicyRunner`` whose checkpoints hold RNG states, never overwrite and load weights-only.

    Under torchrun, build it inside :func:`handover.runner.distributed.process_group`.

    Args:
        env: The vectorised env.
        train_cfg: RSL-RL's runner config (a fresh plain dict: the runner mutates it).
        log_dir: Run directory for checkpoints and metrics; None on the ranks other than 0, which
            then write nothing.
        device: Torch device of the policy.
        deadline: ``time.monotonic()`` after which training stops at the end of an iteration, with
            a checkpoint of that iteration, or None for no budget.
        critic_warmup_iterations: The run's iterations 0..k-1 in which only the critic learns (the
            actor's parameters and observation normaliser held): for a start from
            :mod:`handover.imitate`, whose critic is rough.
        fixed_actor_normalizer: Keep the actor's observation normaliser at the statistics it starts
            with for the whole run (a warm start's: the states the imitation was fitted on).
        warm_start_action_std: The action std the actor gets when :meth:`load` reads a warm start (a checkpoint
            saved before any iteration: :mod:`handover.imitate`'s), instead of the one saved with it; None: that
            one. A checkpoint of a run that has learned keeps its own, so resuming with the same settings goes on.
        restore_env_state: Whether :meth:`load` gives the env the checkpoint's env state (the curriculum
            level): for resuming training, not for acting with the policy.
        evaluator: Called with the actor's mean (observations -> actions) before each checkpoint is written; its
            ``{name: value}`` go into the checkpoint's ``infos["eval"]`` and the metrics (channel ``Eval``),
            and are printed (:class:`handover.evaluation.HeldOutEvaluation`). None: no evaluation.
    """

    def __init__(
        self,
        env: VecEnv,
        train_cfg: dict,
        log_dir: str | Path | None,
        device: str,
        *,
        deadline: float | None = None,
        critic_warmup_iterations: int = 0,
        fixed_actor_normalizer: bool = False,
        warm_start_action_std: float | None = None,
        restore_env_state: bool = True,
        evaluator: Callable[[Callable], dict[str, float]] | None = None,
    ) -> None:
        if critic_warmup_iterations < 0:
            raise ValueError(f"critic_warmup_iterations={critic_warmup_iterations} must be >= 0")
        if not isinstance(fixed_actor_normalizer, bool):
            raise ValueError(f"fixed_actor_normalizer={fixed_actor_normalizer!r}: must be true or false")
        if warm_start_action_std is not None and not (
            isinstance(warm_start_action_std, (int, float)) and not isinstance(warm_start_action_std, bool)
            and warm_start_action_std > 0
        ):
            raise ValueError(f"warm_start_action_std={warm_start_action_std!r}: must be a positive number or null")
        log_dir = None if log_dir is None else str(log_dir)
        super().__init__(env, train_cfg, log_dir=log_dir, device=device)
        self.critic_warmup_iterations = critic_warmup_iterations
        self.fixed_actor_normalizer = fixed_actor_normalizer
        self.warm_start_action_std = warm_start_action_std
        self.restore_env_state = restore_env_state
        self.evaluator = evaluator
        self.iteration_callbacks.extend((self._end_critic_warmup, self._log_value_fit))
        if not self.alg.actor.is_recurrent:  # a recurrent one would need the rollout's hidden states replayed
            self.iteration_callbacks.append(self._log_policy_update)
        self._schedule_after_warmup = self.alg.schedule
        self.logger = ProgressLogger(
            deadline=deadline,
            save_before_stop=lambda: self.save(str(Path(log_dir) / checkpoint_name(self.current_learning_iteration))),
            log_dir=log_dir,
            cfg=self.cfg,
            env_cfg=env.cfg,
            num_envs=env.num_envs,
            is_distributed=self.is_distributed,
            gpu_world_size=self.gpu_world_size,
            gpu_global_rank=self.gpu_global_rank,
            device=device,
        )
        self._saved: dict[str, int | None] = {}  # real path -> iteration this runner saved there

    def _configure_multi_gpu(self) -> None:
        """RSL-RL's distributed setup without its CUDA-only parts, so that gloo on CPU works too.

        RSL-RL 6.1.0 starts an NCCL process group here and refuses any device but
        ``cuda:LOCAL_RANK``. ``handover.train`` sets the devices (``settle_rank``) and joins the
        group (``process_group``: NCCL or gloo) itself; this sets the same attributes and
        ``cfg["multi_gpu"]`` as RSL-RL.
        """
        rank = Rank.from_env()
        self.gpu_world_size, self.gpu_global_rank, self.gpu_local_rank = rank.world_size, rank.rank, rank.local_rank
        self.is_distributed = rank.is_distributed
        self.cfg["multi_gpu"] = None
        if rank.is_distributed:
            if not dist.is_initialized():
                raise RuntimeError("WORLD_SIZE > 1: build the runner inside handover.runner.process_group")
            self.cfg["multi_gpu"] = {
                "global_rank": rank.rank,
                "local_rank": rank.local_rank,
                "world_size": rank.world_size,
            }

    def learn(self, num_learning_iterations: int, init_at_random_ep_len: bool = False) -> None:
        """Run RSL-RL's loop; when the time budget runs out, return after the last iteration (saved)."""
        start = 0 if self.current_learning_iteration is None else self.current_learning_iteration + 1
        self._hold_actor(start < self.critic_warmup_iterations)
        try:
            super().learn(num_learning_iterations, init_at_random_ep_len)
        except TimeBudgetExhausted as stop:
            log.info("%s: stopping", stop)

    def _hold_actor(self, held: bool) -> None:
        """Freeze or free the actor: its parameters (mean and std) and its observation normaliser, whose
        running statistics would otherwise shift its inputs under it (the rollouts' states are not the
        ones it was fitted on). While frozen the learning rate stays fixed: the adaptive schedule would
        read the frozen actor's zero KL as room to raise it, for the critic alone, up to its maximum."""
        actor = self.alg.get_policy()
        for parameter in actor.parameters():
            parameter.requires_grad_(not held)
        normalizer = actor.obs_normalizer
        if isinstance(normalizer, EmpiricalNormalization):  # an Identity without obs_normalization
            # RSL-RL's normaliser stops updating once its count reaches `until`; None: never stops.
            frozen = held or self.fixed_actor_normalizer
            normalizer.until = int(normalizer.count) if frozen else None
        self.alg.schedule = "fixed" if held else self._schedule_after_warmup

    def _end_critic_warmup(self, runner: OnPolicyRunner, it: int, loss_dict: dict, stats_dict: dict) -> None:
        if it == self.critic_warmup_iterations - 1:
            self._hold_actor(False)
            log.info("critic warm-up done after iteration %d: the actor learns from the next one", it)

    def _log_value_fit(self, runner: OnPolicyRunner, it: int, loss_dict: dict, stats_dict: dict) -> None:
        """Log how well the values the critic gave the rollout's states while collecting (before this update, as
        Stable-Baselines3 and CleanRL log it) fit their return targets: the explained variance, the mean error
        (returns - values, which the explained variance ignores) and the targets' std, the scale of both and of
        ``Loss/value``. The update leaves values and targets in the storage until the next rollout."""
        returns, values = self.alg.storage.returns.double(), self.alg.storage.values.double()
        stats_dict[f"{VALUE_FIT_TAG}/explained_variance"] = explained_variance(values, returns)
        stats_dict[f"{VALUE_FIT_TAG}/mean_error"] = float((returns - values).mean())
        stats_dict[f"{VALUE_FIT_TAG}/return_std"] = float(returns.std())

    def _log_policy_update(self, runner: OnPolicyRunner, it: int, loss_dict: dict, stats_dict: dict) -> None:
        """Log :func:`policy_update_stats` of this update on the whole rollout the storage still holds: the actor
        after the update against the log-likelihoods its actions had while collecting (the observation
        normaliser's drift included, as PPO's ratios have it). ``Loss/surrogate`` cannot tell this: it averages
        mini-batches each taken at a different point of the update."""
        storage, actor = self.alg.storage, self.alg.actor
        with torch.no_grad():
            actor(storage.observations.flatten(0, 1), stochastic_output=True)
            new_log_prob = actor.get_output_log_prob(storage.actions.flatten(0, 1))
        stats = policy_update_stats(new_log_prob, storage.actions_log_prob, storage.advantages, self.alg.clip_param)
        stats_dict.update({f"{POLICY_UPDATE_TAG}/{name}": value for name, value in stats.items()})

    def save(self, path: str, infos: dict | None = None) -> None:
        """Write the checkpoint with the RNG states in ``infos["rng"]``, the env steps collected in
        ``infos["env_steps"]``, the env's ``state_dict()`` (if it has one) in ``infos["env"]`` and the
        ``evaluator``'s results in ``infos["eval"]``; refuse an existing file.

        RSL-RL saves the last iteration a second time when it is also a periodic one; that repeat
        is skipped.
        """
        key = os.path.realpath(path)
        if key in self._saved and self._saved[key] == self.current_learning_iteration:
            return
        iteration = self.current_learning_iteration  # None: a runner that has not learned
        data = self.alg.save()
        data["iter"] = iteration
        data["infos"] = {
            **(infos or {}),
            "rng": rng_state(),
            "env_steps": env_steps_at(self.cfg, -1 if iteration is None else iteration),
        }
        if hasattr(self.env, "state_dict"):  # env state a resume needs (the curriculum level)
            data["infos"]["env"] = self.env.state_dict()
        if self.evaluator is not None:
            data["infos"]["eval"] = self._evaluate(iteration)
        write_checkpoint(data, path)
        self._saved[key] = self.current_learning_iteration
        self.logger.save_model(path, self.current_learning_iteration)  # type: ignore[arg-type]

    def _evaluate(self, iteration: int | None) -> dict[str, float]:
        """The evaluator's results for the actor as it is now, logged with ``iteration``'s metrics (RSL-RL saves
        after logging an iteration, whose scalars the writer still holds)."""
        started = time.monotonic()
        policy = self.get_inference_policy(self.device)  # eval mode: the normaliser holds still
        results = self.evaluator(lambda obs: policy(obs.to(self.device)))
        self.alg.train_mode()
        if self.logger.writer is not None and iteration is not None:
            for name, value in results.items():
                self.logger.writer.add_scalar(f"{EVAL_TAG}/{name}", value, iteration)
        shown = ", ".join(f"{name} {value:.3f}" for name, value in results.items())
        log.info("evaluation at iteration %s (%.0f s): %s", iteration, time.monotonic() - started, shown)
        return results

    def load(
        self, path: str, load_cfg: dict | None = None, strict: bool = True, map_location: str | None = None
    ) -> dict:
        """Restore model, optimiser, normaliser, iteration, env-step count, RNG and env states from a checkpoint.

        Unlike ``OnPolicyRunner.load`` the file is read with ``weights_only=True``, by default onto
        the CPU (``load_state_dict`` copies the tensors to the model's and optimiser's device).
        Under torchrun only rank 0 restores the RNG states (they are rank 0's); the other ranks keep
        their ``seed + rank`` ones, or all ranks would draw the same action noise.
        A checkpoint without an iteration (:mod:`handover.imitate`'s warm start) has never stepped its
        optimiser, so the configured one is kept: loading it would replace the configured learning
        rate with the one the checkpoint was written under.

        Raises:
            CheckpointMismatchError: The checkpoint's tensors do not fit the configured model.
        """
        loaded = read_checkpoint(path, map_location=map_location or "cpu")
        check_state_shapes("actor", loaded["actor_state_dict"], self.alg.get_policy())
        check_state_shapes("critic", loaded["critic_state_dict"], self.alg._raw_critic)  # not torch.compile's wrapper
        infos = loaded["infos"] or {}
        if loaded["iter"] is None:
            load_cfg = {**(load_cfg or self.alg.get_default_load_cfg()), "optimizer": False}
        if self.alg.load(loaded, load_cfg, strict) and loaded["iter"] is not None:
            self.current_learning_iteration = loaded["iter"]
            # The metrics count on from the checkpoint's env steps, whatever this run's world count.
            # Checkpoints written before the count was saved assume the same world count.
            logger_cfg = self.cfg["logger"]
            logger_cfg["resumed_iteration"] = loaded["iter"]
            logger_cfg["resumed_env_steps"] = infos.get(
                "env_steps", (loaded["iter"] + 1) * logger_cfg["env_steps_per_iteration"]
            )
        if loaded["iter"] is None and self.warm_start_action_std is not None:
            self._set_action_std(self.warm_start_action_std)
        if "rng" in infos and self.gpu_global_rank == 0:
            set_rng_state(infos["rng"])
        if self.restore_env_state and "env" in infos and hasattr(self.env, "load_state_dict"):
            self.env.load_state_dict(infos["env"])
        return infos

    def _set_action_std(self, std: float) -> None:
        """Give the actor's Gaussian the action std ``std`` in every action dimension, in its own parameterisation."""
        distribution = self.alg.get_policy().distribution
        with torch.no_grad():
            if distribution.std_type == "scalar":
                distribution.std_param.fill_(std)
            else:  # "log", the only other one RSL-RL has
                distribution.log_std_param.fill_(math.log(std))
        log.info("warm start: action std %g", std)


def acting_runner(agent_cfg: Any, env: VecEnv, device: str) -> HandoverRunner:
    """A runner of the ``agent`` config that writes nothing (no log dir): for acting with its policy
    (``get_inference_policy``), freshly initialised or after ``load``, as evaluation and benchmarks do.
    Its ``load`` leaves the env's state alone: acting draws from the env as configured (an evaluation
    from the whole giver box), whatever curriculum level the checkpoint's run had reached."""
    from omegaconf import OmegaConf

    train_cfg = runner_config(OmegaConf.create({"agent": agent_cfg, "save_interval": 0}),
                              env_steps_per_iteration=env.num_envs, metrics_file="unused.mcap")  # fmt: skip
    return HandoverRunner(env, train_cfg, None, device, restore_env_state=False)
