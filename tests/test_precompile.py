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

    identifier = module.get_module_identifier()
    assert artifacts == [tmp_path / identifier / f"{identifier}.sm90.cubin",
                         tmp_path / identifier / f"{identifier}.sm90.ptx"]  # fmt: skip
    cubin, ptx = (path.read_bytes() for path in artifacts)
    assert cubin[:4] == b"\x7fELF"
    assert b".target sm_90" in ptx
    assert (tmp_path / identifier / f"{identifier}.meta").is_file()


@pytest.mark.slow
def test_stepping_the_env_loads_the_task_and_solver_modules():
    names = {module.name for module in load_env_modules(["prism"], [], steps=1)}
    assert {"handover.kernels.reward", "handover.kernels.task_frames", "newton._src.solvers.mujoco.kernels"} <= names


def test_unsupported_arch_is_refused_with_the_allowed_ones(tmp_path, monkeypatch):
    monkeypatch.setattr(wp.config, "kernel_cache_dir", wp.config.kernel_cache_dir)  # restored afterwards
    with pytest.raises(SystemExit, match=r"--arch \[91\]: not an architecture .* allowed: \[.*90.*\]"):
        main(["--arch", "91", "--kernel-cache", str(tmp_path)])
    assert not list(tmp_path.rglob("wp_*")), "nothing is compiled"
