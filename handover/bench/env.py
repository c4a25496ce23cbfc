"""Env throughput: env-steps/s of the whole ``HandoverEnv.step`` with random actions, or with the
actions of the agent's policy network (``--policy mlp``: env + policy inference).

Each case builds the env (scene, reset bank, buffers), takes a first step (graph capture), a few
untimed warm-up steps, then times ``--steps`` steps, then takes ``--buffer-steps`` more, untimed, reading
after each how full the solver's buffers are (the right size of ``njmax``/``nconmax``).
``--policy mlp`` acts with a freshly initialised actor of ``conf/agent/<--agent>``, or with
``--checkpoint`` a trained one (the runner's inference policy, observation normaliser included), as a
rollout does minus the learning; a trained actor grasps and hands over, so its contacts load the
solver as training does. The first env built in the process pays for loading (or, with an empty
``--kernel-cache``, compiling) every Warp module: its ``build_s`` is the cold start; ``warm_build_s``
rebuilds the first case once more with everything loaded.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from handover.bench.common import gpu_memory, use_kernel_cache
from handover.sim.config import compose_config


def add_task_arguments(parser: argparse.ArgumentParser) -> None:
    """The arguments the env and training benches share: which env and agent, where results go."""
    parser.add_argument("--world-counts", type=int, nargs="+", default=[1024, 4096])
    parser.add_argument("--sim", default="gpu", help="preset in conf/sim/ (gpu or cpu)")
    parser.add_argument("--object", default="prism")
    parser.add_argument("--reward", default="dq")
    parser.add_argument("--perturbation", default="none")
    parser.add_argument("--agent", default="default", help="preset in conf/agent/ (its policy network)")
    parser.add_argument("--bank-size", type=int, default=None, help="task.bank_size (default: the task preset's)")
    parser.add_argument("--kernel-cache", default=None, help="Warp kernel cache dir (an empty one: cold start)")
    parser.add_argument("--output", default=None, help="write the results as JSON to this path")
    parser.add_argument("--checkpoint", default=None,
                        help="start from this trained agent (model_<it>.pt or run dir), not a fresh one")  # fmt: skip
    parser.add_argument("overrides", nargs="*", metavar="KEY=VALUE",
                        help="Hydra overrides of the train config, e.g. sim.solver.njmax=500")  # fmt: skip


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_task_arguments(parser)
    parser.add_argument("--policy", choices=["random", "mlp"], default="random",
                        help="uniform random actions, or the agent's actor: env + inference")  # fmt: skip
    parser.add_argument("--graph", choices=["on", "off", "both"], default="both",
                        help="replay one captured graph per step, step eagerly, or measure both")  # fmt: skip
    parser.add_argument("--steps", type=int, default=200, help="timed env steps")
    parser.add_argument("--warmup", type=int, default=10, help="untimed env steps after the first")
    parser.add_argument("--buffer-steps", type=int, default=20,
                        help="untimed env steps after the timed ones: the solver buffers' peak use")  # fmt: skip


def resolve_checkpoint_argument(args: argparse.Namespace) -> None:
    """``--checkpoint``, a file or a run dir, as the file it means: checked before any env is built."""
    if args.checkpoint:
        from handover.runner import resolve_checkpoint

        args.checkpoint = resolve_checkpoint(args.checkpoint)


def task_config(args: argparse.Namespace, worlds: int, *extra: str):
    """``conf/train.yaml`` composed with the bench's choices, ``worlds`` worlds, ``extra`` and then the
    user's overrides."""
    overrides = [f"sim={args.sim}", f"object={args.object}", f"reward={args.reward}", f"agent={args.agent}",
                 f"perturbation={args.perturbation}", f"num_envs={worlds}", f"sim.num_envs={worlds}",
                 *extra]  # fmt: skip
    if args.bank_size is not None:
        overrides.append(f"task.bank_size={args.bank_size}")
    return compose_config(overrides + args.overrides)


def _measure(args: argparse.Namespace, worlds: int, graph: bool) -> dict:
    import torch
    import warp as wp

    from handover.task import make_env

    t0 = time.perf_counter()
    cfg = task_config(args, worlds, f"sim.use_graph={graph}")
    env = make_env(cfg)
    wp.synchronize()
    t1 = time.perf_counter()
    act = _policy(args, cfg, env)
    obs = env.get_observations()
    with torch.inference_mode():
        obs, *_ = env.step(act(obs))
        wp.synchronize()
        t2 = time.perf_counter()
        for _ in range(args.warmup):
            obs, *_ = env.step(act(obs))
        wp.synchronize()
        t3 = time.perf_counter()
        for _ in range(args.steps):
            obs, rewards, _, _ = env.step(act(obs))
        wp.synchronize()
        elapsed = time.perf_counter() - t3
        buffers = _buffer_use(env, act, obs, args.buffer_steps)
    device = env.scene.device
    row = {
        "device": str(device),
        "device_name": device.name,
        "worlds": worlds,
        "graph": graph,
        "policy": args.policy,
        "checkpoint": str(args.checkpoint) if args.checkpoint else None,
        "overrides": args.overrides,
        "njmax": cfg.sim.solver.njmax,
        "nconmax": cfg.sim.solver.nconmax,
        "build_s": round(t1 - t0, 2),
        "first_step_s": round(t2 - t1, 2),
        "env_steps_per_s": round(worlds * args.steps / elapsed),
        "bank_accepted": env.bank.arm_q.shape[0],
        "bank_rejection_rate": round(env.bank.rejection_rate, 3),
        "finite": bool(torch.isfinite(obs["policy"]).all() and torch.isfinite(rewards).all()),
        **buffers,
    }
    row.update(gpu_memory(device))
    del env
    return row


def _buffer_use(env, act, obs, steps: int) -> dict:
    """Peak use of the solver's buffers over ``steps`` more env steps, read after each (its last physics
    step): contacts in the pool all worlds share (``nconmax`` per world), and constraint rows in the
    busiest world (``njmax`` each). Reading stalls the GPU, hence outside the timed steps."""
    data = env.scene.solver.mjw_data
    contacts = rows = 0
    for _ in range(steps):
        obs, *_ = env.step(act(obs))
        contacts = max(contacts, int(data.nacon.numpy()[0]))
        rows = max(rows, int(data.nefc.numpy().max()))
    return {"contacts_peak": contacts, "contact_capacity": data.naconmax, "constraint_rows_peak": rows}


def _policy(args: argparse.Namespace, cfg, env):
    """Observations -> actions: uniform random in [-1, 1], or the agent's actor, freshly initialised or the
    trained one of ``--checkpoint`` (whose contacts are a trained rollout's: the buffers' real load)."""
    import torch

    if args.policy == "random":
        generator = torch.Generator(device=env.device).manual_seed(0)
        shape = (env.num_envs, env.num_actions)
        return lambda obs: torch.rand(shape, generator=generator, device=env.device) * 2 - 1
    from handover.runner import acting_runner

    runner = acting_runner(cfg.agent, env, env.device)
    if args.checkpoint:
        runner.load(str(args.checkpoint))  # CheckpointMismatchError names the tensors of another obs size
    return runner.get_inference_policy(env.device)


def run_env_bench(args: argparse.Namespace) -> list[dict]:
    """Run every (world count, graph mode) case; print one line per case and return the rows."""
    if args.checkpoint and args.policy != "mlp":
        raise ValueError(f"--checkpoint {args.checkpoint} needs --policy mlp, not --policy {args.policy}")
    resolve_checkpoint_argument(args)
    use_kernel_cache(args.kernel_cache)
    modes = {"on": [True], "off": [False], "both": [True, False]}[args.graph]
    results = []
    for worlds in args.world_counts:
        for graph in modes:
            row = _measure(args, worlds, graph)
            if not results:  # everything is loaded now: the same case again is the warm start
                row["warm_build_s"] = _measure(args, worlds, graph)["build_s"]
            results.append(row)
            print(" ".join(f"{k}={v}" for k, v in row.items()), flush=True)
    if args.output:
        Path(args.output).write_text(json.dumps(results, indent=2))
    return results
