"""``python -m handover.report``: reward curves per reward type from real metrics MCAP files."""

import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from handover.logging import McapMetricsWriter
from handover.report import band, reward_curve, reward_figure, reward_type

REPO_DIR = Path(__file__).resolve().parents[2]


def write_run(run_dir: Path, distance: str, seed: int, iterations: int = 20) -> None:
    config = f"seed: {seed}\nreward:\n  distance: {distance}\n"
    with McapMetricsWriter(run_dir, env_steps_per_iteration=64, run_config=config) as writer:
        for it in range(iterations):
            scalars = {"Loss/surrogate": 0.1}
            if it >= 2:  # no finished episode in the first iterations: no Training channel row
                scalars["Training/mean_reward"] = it + seed + (5.0 if distance == "euler" else 0.0)
            writer.log_iteration(it, scalars)


@pytest.fixture
def runs(tmp_path) -> list[Path]:
    dirs = [tmp_path / name for name in ("dq0", "dq1", "euler0")]
    for run_dir, (distance, seed) in zip(dirs, [("dq", 0), ("dq", 1), ("euler", 0)], strict=True):
        write_run(run_dir, distance, seed)
    return dirs


def test_curves_and_band(runs):
    assert [reward_type(r) for r in runs] == ["dq", "dq", "euler"]
    steps, reward = reward_curve(runs[1])
    np.testing.assert_array_equal(steps, (np.arange(2, 20) + 1) * 64)
    np.testing.assert_array_equal(reward, np.arange(2, 20) + 1)
    grid, mean, low, high = band([reward_curve(runs[0]), reward_curve(runs[1])])
    assert grid[0] == 3 * 64 and grid[-1] == 20 * 64
    np.testing.assert_allclose(high - low, 1.0)
    np.testing.assert_allclose(mean, (low + high) / 2)


def test_one_panel_per_reward_type(runs):
    fig = reward_figure(runs)
    assert [ax.get_title() for ax in fig.axes] == ["DQ", "EULER"]
    assert len(fig.axes[0].collections) == 1  # the band


def test_cli_writes_a_png(runs, tmp_path):
    out = tmp_path / "figs" / "curves.png"
    result = subprocess.run([sys.executable, "-m", "handover.report", *map(str, runs), "--out", str(out)],
                            cwd=REPO_DIR, capture_output=True, text=True, timeout=120)  # fmt: skip
    assert result.returncode == 0, result.stderr[-2000:]
    assert "panels DQ, EULER from 3 runs" in result.stdout
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    width, height = struct.unpack(">II", data[16:24])
    assert (width, height) == (2 * 4.5 * 120, 3.5 * 120)
