"""Training throughput: env-steps/s of whole PPO iterations (rollout with policy inference, then the
update), built as ``handover.train`` builds them.

Each case builds the env and the runner of ``conf/train.yaml`` (with ``--agent``), runs ``--warmup``
untimed iterations (the first one captures the graph and, in a fresh process, loads or compiles every
Warp module), then ``--iterations`` timed ones. The runner has no run dir, so nothing is written: no
checkpoints, no metrics. Each row gives the median iteration's env-steps/s (``num_envs`` x
``num_steps_per_env`` / its wall time) and its split into collection and learning, as RSL-RL times them.
``--checkpoint`` starts the runner from a trained agent, as ``handover.train resume=`` does: its rollouts
grasp and carry, so their contacts load the solver as a late training iteration's do (a fresh agent's
hardly touch the object).
``start_s`` is from the start of the first case to the end of its first iteration: the start-up a
training run pays before its first update (imports of Warp, Newton, torch and RSL-RL included; the
interpreter's start and argument parsing not).
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

from handover.bench.common import gpu_memory, use_kernel_cache
from handover.bench.env import add_task_arguments, resolve_checkpoint_argument, task_config


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_task_arguments(parser)
    parser.add_argument("--iterations", type=int, default=10, help="timed PPO iterations")
    parser.add_argument("--warmup", type=int, default=2, help="untimed PPO iterations, the first included")


def _measure(args: argparse.Namespace, worlds: int, started: float | None) -> dict:
    """One case; ``started``: when the bench began, for the first case's ``start_s`` (None for the others)."""
    import warp as wp

    from handover.runner import HandoverRunner, runner_config, seed_everything, settle_sim
    from handover.task import make_env

    t0 = time.perf_counter()
    cfg = task_config(args, worlds)
    settle_sim(cfg)
    seed_everything(cfg.seed)
    env = make_env(cfg)
    steps_per_iteration = env.num_envs * cfg.agent.num_steps_per_env
    train_cfg = runner_config(cfg, env_steps_per_iteration=steps_per_iteration, metrics_file="unused.mcap")
    runner = HandoverRunner(env, train_cfg, None, str(env.device))
    if args.checkpoint:
        runner.load(str(args.checkpoint))
    checkpoint_iteration = runner.current_learning_iteration  # None: fresh, or an imitation's warm start
    wp.synchronize()
    t1 = time.perf_counter()

    iterations = []  # (collection s, learning s, end time) per iteration
    log_iteration = runner.logger.log

    def record(**kwargs) -> None:  # RSL-RL's own collection and learning times, as the training log has them
        iterations.append((kwargs["collect_time"], kwargs["learn_time"], time.perf_counter()))
        log_iteration(**kwargs)

    runner.logger.log = record
    runner.learn(args.warmup + args.iterations)
    timed = iterations[args.warmup:]
    ends = [t1] + [end for *_, end in iterations]  # iteration k ran from ends[k] to ends[k + 1]
    iteration_s = statistics.median(ends[k + 1] - ends[k] for k in range(args.warmup, len(iterations)))
    row = {
        "device": str(env.device),
        "device_name": env.scene.device.name,
        "worlds": worlds,
        "agent": args.agent,
        "checkpoint": str(args.checkpoint) if args.checkpoint else None,
        "checkpoint_iteration": checkpoint_iteration,
        "overrides": args.overrides,
        "env_steps_per_iteration": steps_per_iteration,
        "build_s": round(t1 - t0, 2),
        "first_iteration_s": round(iterations[0][2] - t1, 2),
        **({"start_s": round(iterations[0][2] - started, 2)} if started is not None else {}),
        "iterations": len(timed),
        "env_steps_per_s": round(steps_per_iteration / iteration_s),
        "collection_s": round(statistics.median(c for c, _, _ in timed), 3),
        "learning_s": round(statistics.median(learn for _, learn, _ in timed), 3),
        **gpu_memory(env.scene.device),
    }
    del runner, env
    return row


def run_train_bench(args: argparse.Namespace) -> list[dict]:
    """Run every world count; print one line per case and return the rows."""
    if args.warmup < 1 or args.iterations < 1:
        raise ValueError(f"--warmup {args.warmup}, --iterations {args.iterations}: each must be at least 1 (the "
                         "first iteration captures the graph and loads the kernels, so it is never timed)")  # fmt: skip
    resolve_checkpoint_argument(args)
    use_kernel_cache(args.kernel_cache)
    started = time.perf_counter()
    results = []
    for worlds in args.world_counts:
        row = _measure(args, worlds, None if results else started)  # only the first case starts cold
        results.append(row)
        print(" ".join(f"{k}={v}" for k, v in row.items()), flush=True)
    if args.output:
        Path(args.output).write_text(json.dumps(results, indent=2))
    return results
