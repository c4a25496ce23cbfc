"""Hydra multirun of ``python -m handover.train``: the basic launcher and submitit's local launcher."""

from __future__ import annotations

from pathlib import Path

import yaml

from handover.logging import read_metadata, read_metrics

from ._helpers import METRIC_CHANNELS, TINY, assert_iterations, check_ok, run_app


def _check_sweep(sweep_dir: Path, seeds: list[int]) -> None:
    """One run dir per job, each with its seed in Hydra's overrides and metrics of iterations 0, 1."""
    jobs = sorted(path.name for path in sweep_dir.iterdir() if path.name.isdigit())
    assert jobs == [str(job) for job in range(len(seeds))]
    for job, seed in enumerate(seeds):
        run_dir = sweep_dir / str(job)
        assert f"seed={seed}" in yaml.safe_load((run_dir / ".hydra" / "overrides.yaml").read_text())
        run_config = yaml.safe_load(read_metadata(run_dir / "metrics.mcap")["config"]["yaml"])
        assert (run_config["seed"], run_config["reward"]["distance"], run_config["object"]["name"]) == (
            seed,
            "dq",
            "cylinder",
        )
        metrics = read_metrics(run_dir)
        for channel in METRIC_CHANNELS:
            assert_iterations(metrics[channel], [0, 1])


def test_three_seed_sweep_as_in_the_docs(tmp_path):
    """``reward=dq object=cylinder -m seed=0,1,2`` (``-m`` after overrides) gives three run dirs."""
    sweep_dir = tmp_path / "sweep"
    check_ok(
        run_app(
            "reward=dq",
            "object=cylinder",
            "-m",
            "seed=0,1,2",
            *TINY,
            "max_iterations=2",
            f"hydra.sweep.dir={sweep_dir}",
        )
    )
    _check_sweep(sweep_dir, [0, 1, 2])


def test_submitit_local_launcher(tmp_path):
    """``hydra/launcher=submitit_local`` runs each job in its own process, same run dir layout."""
    sweep_dir = tmp_path / "sweep"
    check_ok(
        run_app(
            "-m",
            "hydra/launcher=submitit_local",
            "reward=dq",
            "object=cylinder",
            "seed=0,1",
            *TINY,
            "max_iterations=2",
            f"hydra.sweep.dir={sweep_dir}",
        )
    )
    _check_sweep(sweep_dir, [0, 1])
    assert list((sweep_dir / ".submitit").glob("*/*_0_log.out"))
