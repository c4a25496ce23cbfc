"""Compile the env's CUDA kernels ahead of time, on any machine (no GPU needed):
``python -m handover.precompile --arch 90 [--kernel-cache DIR] [--formats cubin ptx] [--objects ...] [KEY=VALUE ...]``.

A cold GPU run spends minutes compiling Warp kernels (Newton, MuJoCo-Warp, this package's) before its
first step. This tool builds the env on the Warp CPU device with two worlds for each object, steps it, so
that every Warp module the task uses is loaded with the same specialisations (model sizes, geometry
pairs) a GPU run gets, and then compiles each loaded module for ``--arch`` with NVRTC into the kernel
cache. A GPU machine with the same Warp version and that cache (``WARP_CACHE_PATH``) loads those
modules instead of compiling them. Warp writes CUBIN when the CUDA driver is older than its toolkit and
PTX otherwise (``warp.config.cuda_output``): ``--formats`` makes both by default. Artifacts already in
the cache are kept, so a rerun after a code change compiles only the changed modules. Launches with their own
``block_dim`` (tiled kernels) hash with it: the CPU run keeps each launch's ``block_dim``
(``warp.config.enable_cpu_blocks``) and every variant is compiled. Kernels specialised on the world count
(MuJoCo-Warp's broadphase) and three others still compile on the GPU: 11 modules, 7 s on an H100
(docs/benchmarks.md).
Overrides are Hydra overrides of ``conf/train.yaml``, for the modules of a non-default config.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from handover.sim.config import compose_config, group_choices

FORMATS = ("cubin", "ptx")
OBJECTS = group_choices("object")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--arch", type=int, nargs="+", required=True,
                        help="CUDA compute capabilities without the dot: 90 = H100/H200, 89 = L40S")  # fmt: skip
    parser.add_argument("--formats", nargs="+", choices=FORMATS, default=list(FORMATS))
    parser.add_argument("--objects", nargs="+", choices=OBJECTS, default=OBJECTS,
                        help="conf/object presets whose scenes are built (meshes specialise kernels)")  # fmt: skip
    parser.add_argument("--kernel-cache", default=None, help="Warp kernel cache dir (default: Warp's)")
    parser.add_argument("--steps", type=int, default=3, help="env steps per object, random actions")
    parser.add_argument("overrides", nargs="*", metavar="KEY=VALUE", help="Hydra overrides of conf/train.yaml")


def load_env_modules(objects: list[str], overrides: list[str], steps: int) -> list:
    """Build and step a 2-world CPU env per object; the Warp modules loaded on the way.

    CPU launches normally run with ``block_dim`` 1; keeping the requested one records in each module's
    ``hashers`` the ``block_dim`` variants a GPU run loads.
    """
    import torch
    import warp as wp
    from warp._src.context import user_modules  # Warp's registry of modules; no public accessor

    from handover.task import make_env

    generator = torch.Generator().manual_seed(0)
    cpu_blocks, wp.config.enable_cpu_blocks = wp.config.enable_cpu_blocks, True
    try:
        for name in objects:
            cfg = compose_config([*overrides, f"object={name}", "sim=cpu", "sim.num_envs=2", "task.bank_size=16"])
            env = make_env(cfg)
            for _ in range(steps):
                env.step(torch.rand((env.num_envs, env.num_actions), generator=generator) * 2 - 1)
            del env
    finally:
        wp.config.enable_cpu_blocks = cpu_blocks
    return [module for module in user_modules.values() if module.execs]


def compile_modules(modules: list, archs: list[int], formats: list[str]) -> list[Path]:
    """Compile each module, in its default ``block_dim`` and every one it was launched with, for every arch
    and format into the kernel cache; the artifact paths."""
    import warp as wp

    artifacts = []
    for module in modules:
        default_block_dim = module.options["block_dim"]
        try:
            for block_dim in sorted({default_block_dim, *module.hashers}):  # hashers: one per block_dim used
                module.options["block_dim"] = block_dim  # compile_aot_module builds the default variant
                for fmt in formats:
                    artifacts += wp.compile_aot_module(module, arch=archs, use_ptx=fmt == "ptx")
        finally:
            module.options["block_dim"] = default_block_dim
    return artifacts


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m handover.precompile", description=__doc__.split("\n\n")[0])
    add_arguments(parser)
    args = parser.parse_args(argv)
    import warp as wp

    if args.kernel_cache:
        wp.config.kernel_cache_dir = args.kernel_cache
    wp.init()
    supported = wp.get_cuda_supported_archs()
    unsupported = sorted(set(args.arch) - set(supported))
    if unsupported:
        sys.exit(f"--arch {unsupported}: not an architecture this Warp's NVRTC compiles for; allowed: {supported}")
    t0 = time.perf_counter()
    modules = load_env_modules(args.objects, args.overrides, args.steps)
    t1 = time.perf_counter()
    artifacts = compile_modules(modules, args.arch, args.formats)
    t2 = time.perf_counter()
    size = sum(path.stat().st_size for path in artifacts) / 2**20
    print(f"{len(modules)} modules loaded on CPU in {t1 - t0:.0f} s; {len(artifacts)} artifacts "
          f"({size:.1f} MiB, {'/'.join(args.formats)} for sm_{', sm_'.join(map(str, args.arch))}) in {t2 - t1:.0f} s "
          f"under {wp.config.kernel_cache_dir}")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
