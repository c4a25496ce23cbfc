"""Train the receiver with PPO (RSL-RL): ``python -m handover.train [overrides] [-m sweeps]``.

The config is ``conf/train.yaml`` (groups sim, scene, object, reward, perturbation, task, agent);
see docs/training.md. Each job writes one run dir (``outputs/<date>/<time>`` or
``multirun/<date>/<time>/<job>``) with Hydra's ``.hydra/``, ``train.log``, ``metrics.mcap`` and
``model_<iteration>.pt`` checkpoints. Torch, Warp and RSL-RL are imported inside :func:`train`, so
Hydra rejects a bad override (``reward=quat``) before anything heavy loads.

``torchrun --nproc_per_node=K -m handover.train [overrides]`` trains one policy on K GPUs
(``handover.runner.distributed``); only rank 0 logs and writes the run dir.
"""

from __future__ import annotations

import logging
import os
import sys
import time
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.utils import to_absolute_path
from omegaconf import DictConfig, OmegaConf

from handover.logging import install_sigterm_handler, next_metrics_file_name

log = logging.getLogger(__name__)

REPO_DIR = Path(__file__).resolve().parents[1]
OTHER_RANK_OVERRIDES = (
    "hydra.run.dir=.",
    "hydra.output_subdir=null",
    "hydra/job_logging=stdout",
    "hydra.job_logging.root.level=WARNING",
)
"""Hydra overrides for torchrun's ranks other than 0, which must write nothing: their run dir is the
current dir (it exists, so Hydra creates nothing), without ``.hydra/`` or ``train.log``, and they log
warnings and errors only, to the console. Rank 0 alone has a run dir, so no two ranks can disagree on
its timestamped name."""


@hydra.main(version_base="1.3", config_path="../conf", config_name="train")
def train(cfg: DictConfig) -> None:
    """One training job: build the env and the runner from ``cfg``, optionally resume, and learn."""
    install_sigterm_handler()
    started = time.monotonic()
    from rsl_rl.utils import resolve_callable

    from handover.runner import (
        HandoverRunner,
        Rank,
        process_group,
        resolve_checkpoint,
        runner_config,
        seed_everything,
        settle_rank,
        settle_sim,
    )
    from handover.runner.expert_ppo import ExpertGuidedPPO

    if not isinstance(cfg.git_diff, bool):
        raise ValueError(f"git_diff={cfg.git_diff!r}: must be true or false")
    rank = Rank.from_env()
    run_dir = Path(HydraConfig.get().runtime.output_dir)
    checkpoint = resolve_checkpoint(to_absolute_path(cfg.resume)) if cfg.resume is not None else None
    settle_sim(cfg)
    settle_rank(cfg, rank)
    # built before the seeding, so that the run draws the same numbers with or without it
    evaluator = held_out_evaluation(cfg) if rank.is_main else None
    seed_everything(cfg.seed)

    env = resolve_callable(cfg.env_factory)(cfg)
    device = cfg.device or str(env.device)
    train_cfg = runner_config(
        cfg,
        env_steps_per_iteration=env.num_envs * cfg.agent.num_steps_per_env * rank.world_size,
        metrics_file=next_metrics_file_name(run_dir),
    )
    deadline = started + cfg.time_budget_s if cfg.time_budget_s is not None else None
    with process_group(rank, device):
        runner = HandoverRunner(env, train_cfg, run_dir if rank.is_main else None, device, deadline=deadline,
                                critic_warmup_iterations=cfg.critic_warmup_iterations,
                                fixed_actor_normalizer=cfg.fixed_actor_normalizer,
                                warm_start_action_std=cfg.warm_start_action_std, evaluator=evaluator)  # fmt: skip
        # RSL-RL's code state: the uncommitted changes of each listed repository (its own, if it is installed
        # inside one, and this checkout), in git/ and metrics.mcap.
        if cfg.git_diff:
            runner.add_git_repo_to_log(str(REPO_DIR))
        else:
            runner.logger.git_status_repos.clear()
        if isinstance(runner.alg, ExpertGuidedPPO):  # runner_config chose it for expert.coef != 0
            from handover.scripted import receiver_from_config, scripted_labels

            runner.alg.expert = scripted_labels(env, receiver_from_config(cfg))
        if checkpoint is not None:
            runner.load(str(checkpoint))
            saved_at = runner.current_learning_iteration  # None: saved before any iteration (handover.imitate)
            at = "no iteration yet" if saved_at is None else f"iteration {saved_at}"
            log.info("resumed from %s (%s)", checkpoint, at)

        done = 0 if runner.current_learning_iteration is None else runner.current_learning_iteration + 1
        if done >= cfg.max_iterations:
            log.info("nothing to do: %d of max_iterations=%d iterations are done", done, cfg.max_iterations)
            return
        last = cfg.max_iterations - 1
        worlds = f"{rank.world_size} ranks x {env.num_envs}" if rank.is_distributed else str(env.num_envs)
        log.info("training %s worlds on %s, iterations %d..%d, run dir %s", worlds, device, done, last, run_dir)
        runner.learn(cfg.max_iterations - done)


def held_out_evaluation(cfg: DictConfig):
    """The evaluation of every checkpoint (``eval``, :class:`handover.evaluation.HeldOutEvaluation`), or None for
    ``eval.episodes=0``: per object, an env of the run's config but for the evaluation's seed, its world count
    and no curriculum (the whole giver box), so that it runs the episodes ``handover.evaluate seed=<eval.seed>
    episodes=<eval.episodes>`` runs of a checkpoint with the same env groups.

    Raises:
        ValueError: a negative ``eval.episodes`` or a ``eval.max_worlds`` below 1.
    """
    from rsl_rl.utils import resolve_callable

    from handover.evaluation import HeldOutEvaluation, Thresholds
    from handover.task.multi_object import MultiObjectEnv

    episodes, max_worlds = int(cfg.eval.episodes), int(cfg.eval.max_worlds)
    if episodes < 0 or max_worlds < 1:
        raise ValueError(f"eval.episodes={episodes} must be >= 0 (0: no evaluation), eval.max_worlds={max_worlds} >= 1")
    if episodes == 0:
        return None
    values = OmegaConf.to_container(cfg, resolve=True)
    del values["curriculum"]  # an env without one draws from the whole box, as handover.evaluate's does
    values["seed"] = int(cfg.eval.seed)
    values["num_envs"] = values["sim"]["num_envs"] = min(episodes, max_worlds)
    env = resolve_callable(cfg.env_factory)(OmegaConf.create(values))
    envs = env.envs if isinstance(env, MultiObjectEnv) else {cfg.object.name: env}
    log.info("evaluation of every checkpoint: %d held-out episodes (seed %d) of %s in %d worlds each", episodes,
             cfg.eval.seed, ", ".join(envs), env.num_envs // len(envs))  # fmt: skip
    return HeldOutEvaluation(envs, episodes, Thresholds(**cfg.eval.thresholds), float(cfg.agent.algorithm.gamma))


def main() -> None:
    """Entry point: run :func:`train` under Hydra, with flags such as ``-m`` allowed after overrides.

    Hydra's argparse reads the overrides as one run of positional arguments, so in
    ``reward=dq -m seed=0,1`` the overrides after ``-m`` would be rejected. The overrides (``key=value``
    words) are moved behind the flags, keeping their order.
    """
    args = sys.argv[1:]
    overrides = [arg for arg in args if "=" in arg and not arg.startswith("-")]
    sys.argv = [sys.argv[0], *(arg for arg in args if arg not in overrides), *overrides, *_torchrun_overrides(args)]
    train()


def _torchrun_overrides(args: list[str]) -> tuple[str, ...]:
    """Under torchrun (``WORLD_SIZE`` > 1): refuse a multirun; :data:`OTHER_RANK_OVERRIDES` for ranks > 0.

    Read from the environment like RSL-RL does, before Hydra and without importing torch.
    """
    if int(os.getenv("WORLD_SIZE", "1")) <= 1:
        return ()
    if any(arg in ("-m", "--multirun", "hydra.mode=MULTIRUN") for arg in args):
        sys.exit("torchrun trains one run on several GPUs: no multirun (-m); run a sweep's jobs one by one")
    return OTHER_RANK_OVERRIDES if int(os.getenv("RANK", "0")) != 0 else ()


if __name__ == "__main__":
    main()
