"""Scene throughput: env-steps/s of the bare simulation (no policy, no task logic).

Every world holds the nominal handover pose with constant targets; the timed loop replays the
captured control step. Build time, first step (kernel compilation and graph capture) and the timed
steps are reported separately, so kernel compilation never counts as throughput.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from handover.bench.common import gpu_memory


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--world-counts", type=int, nargs="+", default=[1024, 4096])
    parser.add_argument("--sim", default="gpu", help="preset in conf/sim/ (gpu or cpu)")
    parser.add_argument("--object", default="prism")
    parser.add_argument("--steps", type=int, default=200, help="timed control steps")
    parser.add_argument("--warmup", type=int, default=10, help="untimed control steps after the first")
    parser.add_argument("--no-graph", action="store_true", help="step eagerly instead of replaying a graph")
    parser.add_argument("--output", default=None, help="write the results as JSON to this path")


def run_scene_bench(args: argparse.Namespace) -> list[dict]:
    import warp as wp

    from handover.sim.config import ObjectConfig, SceneConfig, SimConfig, compose_config, node_to
    from handover.sim.scene import HandoverScene

    cfg = compose_config([f"sim={args.sim}", f"object={args.object}"])
    scene_cfg = node_to(SceneConfig, cfg.scene)
    results = []
    for worlds in args.world_counts:
        sim = node_to(SimConfig, cfg.sim, num_envs=worlds, use_graph=not args.no_graph)
        obj = node_to(ObjectConfig, cfg.object)
        t0 = time.perf_counter()
        scene = HandoverScene(sim, scene_cfg, obj)
        q = scene.home_joint_q()
        scene.reset_all_worlds(q, scene.home_target_q(q))
        wp.synchronize()
        t1 = time.perf_counter()
        scene.step()
        wp.synchronize()
        t2 = time.perf_counter()
        for _ in range(args.warmup):
            scene.step()
        wp.synchronize()
        t3 = time.perf_counter()
        for _ in range(args.steps):
            scene.step()
        wp.synchronize()
        elapsed = time.perf_counter() - t3
        row = {
            "device": str(scene.device),
            "device_name": scene.device.name,
            "worlds": worlds,
            "graph": not args.no_graph,
            "build_s": round(t1 - t0, 2),
            "first_step_s": round(t2 - t1, 2),
            "env_steps_per_s": round(worlds * args.steps / elapsed),
            "physics_steps_per_s": round(worlds * args.steps * sim.substeps / elapsed),
            # physics steps summed over worlds; neither counter is reset during the bench
            "overflowing_world_steps": int(scene.overflow_count.numpy().sum()),
            "iteration_limited_world_steps": int(scene.iteration_limit_count.numpy().sum()),
            "finite": bool(np.isfinite(scene.state.body_q.numpy()).all()),
            **gpu_memory(scene.device),
        }
        results.append(row)
        print(" ".join(f"{k}={v}" for k, v in row.items()), flush=True)
        del scene
    if args.output:
        Path(args.output).write_text(json.dumps(results, indent=2))
    return results
