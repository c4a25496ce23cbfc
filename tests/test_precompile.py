"""``python -m handover.precompile``: CUDA kernels compiled on the CPU machine land where a GPU looks."""

from __future__ import annotations

import pytest
import warp as wp

import handover.kernels.distances
from handover.precompile import compile_modules, load_env_modules, main


def test_artifacts_are_named_as_a_gpu_run_looks_them_up(tmp_path, monkeypatch):
    """One cubin and one PTX per arch in <cache>/<module id>/, real sm_90 code (no GPU here)."""
    monkeypatch.setattr(wp.config, "kernel_cache_dir", str(tmp_path))
    module = wp.get_module(handover.kernels.distances.__name__)
    artifacts = compile_modules([module], archs=[90], formats=["cubin", "ptx"])

    identifier = module.get_module_identifier()  # the default block_dim's, which a GPU launch uses
    expected = [tmp_path / identifier / f"{identifier}.sm90.cubin", tmp_path / identifier / f"{identifier}.sm90.ptx"]
    assert set(expected) <= set(artifacts)
    cubin, ptx = (path.read_bytes() for path in expected)
    assert cubin[:4] == b"\x7fELF"
    assert b".target sm_90" in ptx
    assert (tmp_path / identifier / f"{identifier}.meta").is_file()


@wp.kernel
def _tiled_sum(values: wp.array2d(dtype=float), sums: wp.array(dtype=float)):
    row = wp.tid()
    sums[row] = wp.tile_sum(wp.tile_load(values[row], shape=8))[0]


def test_every_block_dim_a_module_was_launched_with_is_compiled(tmp_path, monkeypatch):
    """A tiled launch's block_dim is part of its module hash on the GPU: each variant gets its own cubin."""
    monkeypatch.setattr(wp.config, "kernel_cache_dir", str(tmp_path))
    monkeypatch.setattr(wp.config, "enable_cpu_blocks", True)  # as load_env_modules runs the env
    values, sums = wp.ones((3, 8), dtype=float, device="cpu"), wp.zeros(3, dtype=float, device="cpu")
    wp.launch_tiled(_tiled_sum, dim=[3], inputs=[values, sums], block_dim=64, device="cpu")
    assert sums.numpy().tolist() == [8.0, 8.0, 8.0]
    module = _tiled_sum.module
    default_block_dim = module.options["block_dim"]

    artifacts = compile_modules([module], archs=[90], formats=["cubin"])

    block_dims = {default_block_dim, *module.hashers}
    identifiers = {module.get_module_identifier(block_dim=block_dim) for block_dim in block_dims}
    assert 64 in block_dims and len(identifiers) == len(block_dims)
    assert {path.parent.name for path in artifacts} == identifiers
    assert all(path.read_bytes()[:4] == b"\x7fELF" for path in artifacts)
    assert module.options["block_dim"] == default_block_dim, "the module's default is restored"


@pytest.mark.slow
def test_stepping_the_env_loads_the_task_and_solver_modules_with_their_block_dims():
    modules = load_env_modules(["prism"], [], steps=1)
    names = {module.name for module in modules}
    assert {"handover.kernels.reward", "handover.kernels.task_frames", "newton._src.solvers.mujoco.kernels"} <= names
    tiled_ik = next(module for module in modules if module.name.startswith("_lm_solve_tiled"))
    assert set(tiled_ik.hashers) - {1, 256}, "the tiled IK solver's own block_dim was recorded"
    assert not wp.config.enable_cpu_blocks, "the CPU launch policy is restored"


def test_unsupported_arch_is_refused_with_the_allowed_ones(tmp_path, monkeypatch):
    monkeypatch.setattr(wp.config, "kernel_cache_dir", wp.config.kernel_cache_dir)  # restored afterwards
    with pytest.raises(SystemExit, match=r"--arch \[91\]: not an architecture .* allowed: \[.*90.*\]"):
        main(["--arch", "91", "--kernel-cache", str(tmp_path)])
    assert not list(tmp_path.rglob("wp_*")), "nothing is compiled"
