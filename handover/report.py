"""Training reward curves (paper Fig. 5): ``python -m handover.report <run dirs...> [--out curves.png]``.

Each run dir's metrics (``metrics.mcap`` and its resumes) gives ``Training/mean_reward`` against env
steps; runs are grouped by the reward type of their config (``reward.distance`` in the ``config``
metadata record, so seeds of one reward type share a panel). A panel shows the mean over seeds,
interpolated on a common env-step grid up to the shortest run, with a min-max band.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import yaml

from handover.logging import metrics_files, read_metadata, read_metrics

GRID_POINTS = 200


def reward_type(run_dir: Path) -> str:
    """The run's ``reward.distance`` (dq, euler, matrix) from its metrics file's ``config`` record."""
    config = read_metadata(metrics_files(run_dir)[0]).get("config", {}).get("yaml")
    reward = (yaml.safe_load(config) or {}).get("reward", {}) if config else {}
    return str(reward.get("distance", "unknown"))


def reward_curve(run_dir: Path) -> tuple[np.ndarray, np.ndarray]:
    """(env steps, mean reward) of the iterations that had finished episodes."""
    table = read_metrics(run_dir).get("Training")
    if table is None or "mean_reward" not in table:
        raise ValueError(f"{run_dir}: no Training/mean_reward in its metrics (no finished episode yet?)")
    steps, reward = table["env_steps"].astype(float), table["mean_reward"].astype(float)
    keep = np.isfinite(reward)
    return steps[keep], reward[keep]


def band(curves: list[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(grid, mean, min, max) of the curves on a common grid up to the shortest curve's last step."""
    start = max(steps[0] for steps, _ in curves)
    stop = min(steps[-1] for steps, _ in curves)
    grid = np.linspace(start, stop, GRID_POINTS) if stop > start else np.array([start])
    values = np.stack([np.interp(grid, steps, reward) for steps, reward in curves])
    return grid, values.mean(axis=0), values.min(axis=0), values.max(axis=0)


def reward_figure(run_dirs: list[Path]):
    """The matplotlib figure: one panel per reward type, sorted by name."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {}
    for run_dir in run_dirs:
        groups.setdefault(reward_type(run_dir), []).append(reward_curve(run_dir))
    names = sorted(groups)
    fig, axes = plt.subplots(1, len(names), figsize=(4.5 * len(names), 3.5), squeeze=False, sharey=True)
    for ax, name in zip(axes[0], names, strict=True):
        grid, mean, low, high = band(groups[name])
        ax.plot(grid, mean, label=f"mean of {len(groups[name])} seed(s)")
        ax.fill_between(grid, low, high, alpha=0.3, label="min-max")
        ax.set_title(name.upper())
        ax.set_xlabel("env steps")
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right")
    axes[0][0].set_ylabel("mean episode reward")
    fig.tight_layout()
    return fig


def plot_reward_curves(run_dirs: list[Path], out: Path) -> list[str]:
    """Write the figure to ``out`` (PNG); returns the panels' titles."""
    import matplotlib.pyplot as plt

    fig = reward_figure(run_dirs)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return [ax.get_title() for ax in fig.axes]


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dirs", nargs="+", type=Path)
    parser.add_argument("--out", type=Path, default=Path("reward_curves.png"))
    args = parser.parse_args(argv)
    panels = plot_reward_curves(args.run_dirs, args.out)
    print(f"wrote {args.out}: panels {', '.join(panels)} from {len(args.run_dirs)} runs")


if __name__ == "__main__":
    main()
