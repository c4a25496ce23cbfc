"""Micro-benchmark: the Warp reward step against the same maths in plain PyTorch.

One "reward step" is what the task runs per policy step: contacts from forces
(``aggregate_contacts``), the three pose distances (``compute_reward_distances``) and the phased
reward (``compute_handover_reward``). Warm-up steps (kernel compilation, allocator) are excluded.
``python -m handover.bench kernels --help`` lists the options.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from typing import Any

import numpy as np

from handover.kernels.config import DISTANCES, RewardConfig, contact_layout

SENSOR_CLASSES = ["proximal", "medial", "fingertip"] * 3 + ["thumb"] * 4 + ["palm"] + ["other"] * 3
"""A representative 17-sensor receiver-hand layout."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the bench's command-line options to ``parser``."""
    parser.add_argument("--world-counts", type=int, nargs="+", default=[4096, 16384, 65536])
    parser.add_argument("--distances", nargs="+", choices=DISTANCES, default=list(DISTANCES))
    parser.add_argument("--devices", nargs="+", default=None, help="default: cpu, plus cuda:0 if present")
    parser.add_argument("--warmup", type=int, default=3, help="untimed steps before timing")
    parser.add_argument("--min-time", type=float, default=0.5, help="time each case for at least this [s]")
    parser.add_argument("--min-iterations", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--torch-threads",
        type=int,
        default=1,
        help="torch CPU threads (default 1, as Warp runs CPU kernels on one thread; 0: torch's default)",
    )
    parser.add_argument("--output", default=None, help="write the results as JSON to this path")


def _inputs(rng: np.random.Generator, n: int) -> dict[str, np.ndarray]:
    def poses():
        q = rng.normal(size=(n, 4))
        q /= np.linalg.norm(q, axis=1, keepdims=True)
        return rng.uniform(-1, 1, (n, 3)).astype(np.float32), q.astype(np.float32)

    s = len(SENSOR_CLASSES)
    return {
        "poses": [poses() for _ in range(4)],
        "robots": rng.uniform(0, 1, n).astype(np.float32),
        "object": rng.uniform(0, 1, n).astype(np.float32),
        "force": (rng.exponential(0.5, (n, s)) * (rng.random((n, s)) < 0.2)).astype(np.float32),
        "success": rng.random(n) < 0.05,
        "slipped": np.zeros(n, dtype=bool),
    }


def _time(step, sync, warmup: int, min_time: float, min_iterations: int) -> float:
    """Mean wall time of one call of ``step`` [s], after ``warmup`` untimed calls."""
    for _ in range(warmup):
        step()
    sync()
    iterations, start = 0, time.perf_counter()
    while iterations < min_iterations or time.perf_counter() - start < min_time:
        step()
        iterations += 1
    sync()
    return (time.perf_counter() - start) / iterations


def _warp_step(cfg: RewardConfig, data: dict, device: str):
    import warp as wp

    from handover import kernels as hk

    n = len(data["robots"])
    units, thumb = contact_layout(cfg, SENSOR_CLASSES)
    poses = [wp.array(np.concatenate(p, 1), dtype=wp.transform, device=device) for p in data["poses"]]
    b = {
        "force": wp.array(data["force"], dtype=float, device=device),
        "units": wp.array(units, dtype=wp.int32, device=device),
        "thumb": wp.array(thumb, dtype=wp.bool, device=device),
        "robots": wp.array(data["robots"], dtype=float, device=device),
        "object": wp.array(data["object"], dtype=float, device=device),
        "success": wp.array(data["success"], dtype=wp.bool, device=device),
        "slipped": wp.array(data["slipped"], dtype=wp.bool, device=device),
        "contact": wp.zeros((n, len(SENSOR_CLASSES)), dtype=wp.bool, device=device),
        "sums": [wp.zeros(n, dtype=float, device=device) for _ in range(3)],
        "count": wp.zeros(n, dtype=wp.int32, device=device),
        "grasp": wp.zeros(n, dtype=wp.bool, device=device),
        "dist": [wp.zeros(n, dtype=wp.vec3, device=device) for _ in range(3)],
        "reward": wp.zeros(n, dtype=float, device=device),
        "terms": wp.zeros((n, len(hk.REWARD_TERM_NAMES)), dtype=float, device=device),
    }
    state = hk.create_reward_state(n, device)
    dparams, rparams = hk.distance_params_from_config(cfg), hk.reward_params_from_config(cfg)

    def step():
        hk.launch_aggregate_contacts(
            force=b["force"],
            force_threshold=cfg.contact_force_threshold,
            weight_units=b["units"],
            thumb_mask=b["thumb"],
            grasp_threshold_units=cfg.grasp_threshold_units,
            contact=b["contact"],
            weighted=b["sums"][0],
            count=b["count"],
            thumb_weighted=b["sums"][1],
            nonthumb_weighted=b["sums"][2],
            grasp=b["grasp"],
        )
        hk.launch_compute_reward_distances(
            hand_pose=poses[0],
            back_pose=poses[1],
            grasp_pose=poses[2],
            target_pose=poses[3],
            params=dparams,
            hand_distance=b["dist"][0],
            back_distance=b["dist"][1],
            target_distance=b["dist"][2],
        )
        hk.launch_compute_handover_reward(
            hand_distance=b["dist"][0],
            back_distance=b["dist"][1],
            target_distance=b["dist"][2],
            robots_distance=b["robots"],
            object_distance=b["object"],
            contact=b["contact"],
            contact_weight_units=b["units"],
            contact_thumb_mask=b["thumb"],
            success=b["success"],
            slipped=b["slipped"],
            params=rparams,
            state=state,
            reward=b["reward"],
            terms=b["terms"],
        )

    return step, lambda: wp.synchronize_device(device)


def _torch_step(cfg: RewardConfig, data: dict, device: str):
    import torch

    from handover.bench.torch_reward import TorchReward

    units, thumb = contact_layout(cfg, SENSOR_CLASSES)
    t = {k: torch.as_tensor(v, device=device) for k, v in data.items() if k != "poses"}
    poses = [tuple(torch.as_tensor(x, device=device) for x in p) for p in data["poses"]]
    reward = TorchReward(cfg, units, thumb, len(data["robots"]), device)

    def step():
        reward.step(*poses, t["robots"], t["object"], t["force"], t["success"], t["slipped"])

    sync = torch.cuda.synchronize if device.startswith("cuda") else (lambda: None)
    return step, sync


def run_kernels_bench(args: argparse.Namespace) -> dict[str, Any]:
    """Time the Warp and PyTorch reward steps for every device, distance and world count.

    Returns:
        ``{"machine": {...}, "results": [{device, distance, world_count, warp_ms, torch_ms,
        warp_mworlds_per_s, torch_mworlds_per_s, speedup}, ...]}``; also written to
        ``args.output`` as JSON when given.
    """
    import torch
    import warp as wp

    wp.config.log_level = wp.LOG_WARNING  # no module-load lines between the timings
    wp.init()
    if args.torch_threads > 0:
        torch.set_num_threads(args.torch_threads)
    devices = args.devices or (["cpu"] + (["cuda:0"] if wp.is_cuda_available() else []))
    machine = {
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(),
        "torch_threads": torch.get_num_threads(),
        "warp": wp.__version__,
        "torch": torch.__version__,
        "gpus": [wp.get_device(d).name for d in devices if d.startswith("cuda")],
    }
    print(HEADER, flush=True)
    results = []
    for device in devices:
        for distance in args.distances:
            cfg = RewardConfig(distance=distance)
            for n in args.world_counts:
                data = _inputs(np.random.default_rng(args.seed), n)
                timing = {}
                for name, make in (("warp", _warp_step), ("torch", _torch_step)):
                    step, sync = make(cfg, data, device)
                    timing[name] = _time(step, sync, args.warmup, args.min_time, args.min_iterations)
                results.append(
                    {
                        "device": device,
                        "distance": distance,
                        "world_count": n,
                        "warp_ms": 1e3 * timing["warp"],
                        "torch_ms": 1e3 * timing["torch"],
                        "warp_mworlds_per_s": n / timing["warp"] / 1e6,
                        "torch_mworlds_per_s": n / timing["torch"] / 1e6,
                        "speedup": timing["torch"] / timing["warp"],
                    }
                )
                print(_row(results[-1]), flush=True)
    gpus = ", ".join(machine["gpus"]) or "none"
    print(
        f"\n{machine['processor']}, {machine['cpu_count']} CPUs, torch {machine['torch']} "
        f"({machine['torch_threads']} threads), warp {machine['warp']}, GPUs: {gpus}"
    )
    report = {"machine": machine, "results": results}
    if args.output:
        with open(args.output, "w", encoding="utf-8") as stream:
            json.dump(report, stream, indent=2)
    return report


HEADER = (
    "| device | distance | worlds | warp [ms/step] | torch [ms/step] | warp [M worlds/s] | "
    "torch [M worlds/s] | torch/warp |\n|---|---|---:|---:|---:|---:|---:|---:|"
)


def _row(r: dict[str, Any]) -> str:
    return (
        f"| {r['device']} | {r['distance']} | {r['world_count']} | "
        f"{r['warp_ms']:.3f} | {r['torch_ms']:.3f} | "
        f"{r['warp_mworlds_per_s']:.2f} | {r['torch_mworlds_per_s']:.2f} | {r['speedup']:.2f} |"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m handover.bench kernels", description=__doc__)
    add_arguments(parser)
    run_kernels_bench(parser.parse_args(argv))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
