"""The paper's figures from MCAP files: ``python -m handover.report <dirs...> [--out-dir figures]``.

- ``reward_curves.png`` (Fig. 5), from every given dir with training metrics (``metrics.mcap`` and its
  resumes): ``Training/mean_reward`` against env steps, runs grouped by the reward type of their config
  (``reward.distance`` in the ``config`` metadata record, so seeds of one reward type share a panel).
  A panel shows the mean over seeds, interpolated on a common env-step grid up to the shortest run,
  with a min-max band. Runs of one reward type whose configs differ in more than how they were driven
  (``RUN_BOOKKEEPING``: seed, resume, time budget, ...) are not pooled as seeds: each such variant gets its own
  mean and band, labelled with the settings it differs in.
- ``held_out_curves.png``, from every given training run that evaluated its checkpoints (``handover.train
  eval.episodes=N``, channel ``Eval`` of its metrics): one panel per object, the total success of the actor's
  mean on the held-out episodes against env steps, a line per run (beyond the paper).
- ``held_out.md``, from the same runs: per run, every evaluated checkpoint's total success and indetermination
  per object and the mean over the objects, and the checkpoint with the highest mean.
- ``distance_minimisation.png`` (Fig. 7) and ``distance_minimisation.json``, from every ``eval.mcap``
  in or below the given dirs (``handover.evaluate`` and ``handover.tables`` outputs): per reward type a
  row of three panels, global, translational and rotational d(hand frame, grasp frame) in that reward's
  own distance, over the approach of the §9-successful episodes (``--approach-episodes grasped``: of
  every episode that reached a grasp, for agents that hand little over), from reset to the grasp (time
  normalised to that span), mean with a 25-75 % band; the rotation panel gives the mean relative
  reduction of the rotation distance, 1 - d_rot(last) / d_rot(reset) (paper: about 43 % for DQ). A reward
  type without such episodes is left out of the figure (with a warning; ``episodes`` 0 in the JSON).

Existing output files are never overwritten.
"""

from __future__ import annotations

import argparse
import json
import logging
from pathlib import Path

import numpy as np
import yaml

from handover.evaluate import write_new
from handover.evaluation import DISTANCE_PARTS
from handover.logging import flatten, metrics_files, read_metadata, read_metrics, read_tables

GRID_POINTS = 200
APPROACH_EPISODES = {"successful": ("success", "indetermination"), "grasped": None}
"""Fig. 7's episodes: the §9 successes (the paper's), or every episode that reached a grasp (any outcome)."""

log = logging.getLogger(__name__)


DISTANCE_PANELS = ("global", "translation", "rotation")
"""Fig. 7 columns: the ``distances`` channel's ``hand_total``, ``hand_translation`` and ``hand_rotation``."""


def run_config(mcap_path: Path) -> dict:
    """The resolved config of the run that wrote ``mcap_path`` (its ``config`` metadata record; {} if none)."""
    config = read_metadata(mcap_path).get("config", {}).get("yaml")
    return (yaml.safe_load(config) or {}) if config else {}


def training_config(run_dir: Path) -> dict:
    """The resolved config of a training run, from its first metrics file ({} if it has none)."""
    files = metrics_files(run_dir)
    return run_config(files[0]) if files else {}


def reward_type(config: dict) -> str:
    """The config's ``reward.distance`` (dq, euler, matrix)."""
    return str(config.get("reward", {}).get("distance", "unknown"))


def _pyplot():
    """``matplotlib.pyplot`` on the file-only Agg backend (no display needed), imported on first use."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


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


RUN_BOOKKEEPING = ("seed", "resume", "max_iterations", "time_budget_s", "save_interval", "git_diff", "device", "eval")
"""Top-level config keys that say how a run was driven, not what it learns: runs that differ only in these are
seeds of one experiment."""


def variant_labels(configs: list[dict]) -> list[str]:
    """Per config, the settings in which the configs differ (a ``key=value`` line each, bookkeeping left out); ""
    for each when they agree but for bookkeeping, as seeds of one experiment do."""
    flats = [{k: v for k, v in flatten(c, ".").items() if k.split(".")[0] not in RUN_BOOKKEEPING} for c in configs]
    keys = sorted({key for flat in flats for key in flat})
    differing = [key for key in keys if len({repr(flat.get(key)) for flat in flats}) > 1]
    return ["\n".join(f"{key}={flat.get(key)}" for key in differing) for flat in flats]


def reward_figure(run_dirs: list[Path]):
    """The matplotlib figure: one panel per reward type, sorted by name; in a panel, a mean and band per
    variant (``variant_labels``)."""
    plt = _pyplot()
    configs = {run_dir: training_config(run_dir) for run_dir in run_dirs}
    groups: dict[str, list[Path]] = {}
    for run_dir, config in configs.items():
        groups.setdefault(reward_type(config), []).append(run_dir)
    names = sorted(groups)
    fig, axes = plt.subplots(1, len(names), figsize=(4.5 * len(names), 3.5), squeeze=False, sharey=True)
    for ax, name in zip(axes[0], names, strict=True):
        labels = variant_labels([configs[run_dir] for run_dir in groups[name]])
        variants: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {}
        for run_dir, label in zip(groups[name], labels, strict=True):
            variants.setdefault(label, []).append(reward_curve(run_dir))
        for i, (label, curves) in enumerate(sorted(variants.items())):
            grid, mean, low, high = band(curves)
            seeds = f"mean of {len(curves)} seed(s)"
            (line,) = ax.plot(grid, mean, label=f"{label}\n{seeds}" if label else seeds)
            ax.fill_between(grid, low, high, alpha=0.3, color=line.get_color(), label=None if i else "min-max")
        ax.set_title(name.upper())
        ax.set_xlabel("env steps")
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right" if len(variants) == 1 else "upper left", fontsize=10 if len(variants) == 1 else 6)
    axes[0][0].set_ylabel("mean episode reward")
    fig.tight_layout()
    return fig


TOTAL_SUCCESS = "/total_success"
"""Suffix of the ``Eval`` fields the held-out curves show (``<object>/total_success``)."""
INDETERMINATION = "/indetermination"


def evaluated_objects(table: dict[str, np.ndarray]) -> list[str]:
    """The objects of an ``Eval`` table, in its order."""
    return [key.removesuffix(TOTAL_SUCCESS) for key in table if key.endswith(TOTAL_SUCCESS)]


def held_out_curves(run_dir: Path) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """``{object: (env steps, total success)}`` of the run's checkpoint evaluations; {} if it made none."""
    table = read_metrics(run_dir).get("Eval", {})
    steps = table.get("env_steps", np.array([])).astype(float)
    return {name: (steps, table[name + TOTAL_SUCCESS].astype(float)) for name in evaluated_objects(table)}


def held_out_table(run_dirs: list[Path]) -> str:
    """``held_out.md``: a section per run (:func:`held_out_section`)."""
    lines = ["# Held-out evaluation of the checkpoints", "",
             "Total success (success + indetermination) of the actor's mean on the run's held-out episodes, in %,",
             "indeterminations in brackets (`handover.train eval.episodes=N`); mean: over the objects.", ""]
    return "\n".join([*lines, *(line for run_dir in run_dirs for line in held_out_section(run_dir))])


def held_out_section(run_dir: Path) -> list[str]:
    """The markdown lines of one run: a row per evaluated checkpoint (iteration, env steps, total success
    [indetermination] per object in %, their mean), then the checkpoint whose mean is highest."""
    table = read_metrics(run_dir)["Eval"]
    objects = evaluated_objects(table)
    total, indetermination = (100 * np.stack([table[name + suffix] for name in objects], axis=1).astype(float)
                              for suffix in (TOTAL_SUCCESS, INDETERMINATION))  # fmt: skip
    mean = total.mean(axis=1)
    evaluation = run_config(metrics_files(run_dir)[-1]).get("eval", {})
    lines = [f"## {run_dir}", "",
             f"{evaluation.get('episodes', '?')} episodes per object, seed {evaluation.get('seed', '?')}.", "",
             f"| iteration | env steps | {' | '.join(objects)} | mean |",
             f"|---:|---:|{'---:|' * len(objects)}---:|"]  # fmt: skip
    for row, iteration in enumerate(table["iteration"]):
        cells = [f"{t:.1f} [{i:.1f}]" for t, i in zip(total[row], indetermination[row], strict=True)]
        lines.append(f"| {iteration} | {table['env_steps'][row]:,} | {' | '.join(cells)} | {mean[row]:.1f} |")
    best = int(np.nanargmax(mean))
    iteration = table["iteration"][best]
    return [*lines, "", f"Highest mean: iteration {iteration} (`model_{iteration}.pt`), {mean[best]:.1f} %. Chosen on "
            "these same episodes, that figure is biased upwards: for a number to report, evaluate the checkpoint "
            "on other episodes (`handover.evaluate seed=...`, another seed than these).", ""]


def held_out_figure(curves: dict[Path, dict[str, tuple[np.ndarray, np.ndarray]]]):
    """One panel per object (in the order the runs list them), a line per run that evaluated it; ``curves`` maps
    each run dir to its :func:`held_out_curves`."""
    plt = _pyplot()
    objects = list(dict.fromkeys(name for by_object in curves.values() for name in by_object))
    fig, axes = plt.subplots(1, len(objects), figsize=(4.5 * len(objects), 3.5), squeeze=False, sharey=True)
    for ax, name in zip(axes[0], objects, strict=True):
        for run_dir, by_object in curves.items():
            if name in by_object:
                ax.plot(*by_object[name], marker="o", ms=3, label=str(run_dir))
        ax.set_title(name)
        ax.set_xlabel("env steps")
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right", fontsize=7)
    axes[0][0].set_ylabel("total success, held-out, mean actions")
    fig.tight_layout()
    return fig


def episode_distances(eval_mcap: Path, frame: str = "hand",
                      outcomes=("success", "indetermination")) -> dict[tuple[int, int], np.ndarray]:  # fmt: skip
    """``{(world, episode): (steps, 4)}`` from reset on, in step order, of the ``eval.mcap``'s episodes with
    one of ``outcomes`` (default: the §9 successes; None: all): columns total, translation, rotation of the
    ``frame`` distance (``hand``: d(hand, grasp); ``target``: d(grasp, target)) and ``grasped`` (0 / 1)."""
    tables = read_tables(eval_mcap)
    episodes, rows = tables["episodes"], tables.get("distances", {})
    listed = zip(episodes["world"], episodes["episode"], episodes["outcome"], strict=True)
    series: dict[tuple[int, int], list] = {(w, k): [] for w, k, outcome in listed
                                           if outcomes is None or outcome in outcomes}  # fmt: skip
    names = ("world", "episode", "t", *(f"{frame}_{part}" for part in DISTANCE_PARTS), "grasped")
    for world, episode, t, *values in zip(*(rows.get(name, []) for name in names), strict=True):
        for w, k, step, *d in zip(world, episode, t, *values, strict=True):
            if (w, k) in series:
                series[(w, k)].append((step, *d))
    return {key: np.array(sorted(s), dtype=float)[:, 1:] for key, s in series.items() if s}


def approach_series(eval_mcap: Path, episodes: str = "successful") -> list[np.ndarray]:
    """The approaches (:func:`approach`) of the ``eval.mcap``'s ``episodes`` (a key of APPROACH_EPISODES)."""
    outcomes = APPROACH_EPISODES[episodes]
    series = episode_distances(eval_mcap, outcomes=outcomes).values()
    return [approach(s) for s in series if outcomes is not None or s[:, 3].any()]


def approach(series: np.ndarray) -> np.ndarray:
    """The rows of one episode's series from reset to the first grasped step (all of it if never grasped)."""
    grasped = np.flatnonzero(series[:, 3])
    return series[: grasped[0] + 1] if len(grasped) else series


def relative_reduction(series: list[np.ndarray], column: int = 2) -> float:
    """Mean over episodes of 1 - d(last) / d(reset) of one distance column (rotation by default)."""
    return float(np.mean([1.0 - s[-1, column] / s[0, column] for s in series if s[0, column] > 0]))


def _normalised(series: list[np.ndarray]) -> np.ndarray:
    """The episodes on a common grid of GRID_POINTS over their own span: (episodes, GRID_POINTS, 3)."""
    grid = np.linspace(0.0, 1.0, GRID_POINTS)
    return np.stack([np.stack([np.interp(grid, np.linspace(0.0, 1.0, len(s)), s[:, c]) for c in range(3)], axis=1)
                     if len(s) > 1 else np.repeat(s[:, :3], GRID_POINTS, axis=0) for s in series])  # fmt: skip


def distance_figure(eval_files: list[Path], episodes: str = "successful"):
    """Fig. 7: one row per reward type (sorted) with ``episodes`` to show, panels global / translation /
    rotation; and the reductions per reward type (``{"episodes": 0}`` for one left out)."""
    plt = _pyplot()
    groups: dict[str, list[np.ndarray]] = {}
    for path in eval_files:
        groups.setdefault(reward_type(run_config(path)), []).extend(approach_series(path, episodes))
    reductions = {name: {"episodes": 0} for name, series in groups.items() if not series}
    names = sorted(name for name, series in groups.items() if series)
    if not names:
        raise ValueError(f"no {episodes} episode with distances in the {len(eval_files)} evaluations "
                         f"(reward types {', '.join(sorted(groups))})")  # fmt: skip
    for name in sorted(reductions):
        log.warning("Fig. 7 leaves out %s: no %s episode with distances in its evaluations", name.upper(), episodes)
    fig, axes = plt.subplots(len(names), 3, figsize=(13.5, 3.2 * len(names)), squeeze=False)
    for row, name in zip(axes, names, strict=True):
        series = groups[name]
        reductions[name] = {"rotation": relative_reduction(series, 2), "translation": relative_reduction(series, 1),
                            "global": relative_reduction(series, 0), "episodes": len(series)}  # fmt: skip
        values, grid = _normalised(series), np.linspace(0.0, 1.0, GRID_POINTS)
        for c, (ax, panel) in enumerate(zip(row, DISTANCE_PANELS, strict=True)):
            low, mid, high = np.percentile(values[:, :, c], [25, 50, 75], axis=0)
            ax.plot(grid, values[:, :, c].mean(axis=0), label=f"mean of {len(series)} {episodes} episodes")
            ax.plot(grid, mid, ls="--", lw=0.8, label="median")
            ax.fill_between(grid, low, high, alpha=0.3, label="25-75 %")
            title = f"{name.upper()}: {panel}"
            if panel != "global":
                title += f" ({-100 * reductions[name][panel]:+.0f} %)"
            ax.set_title(title)
            ax.set_xlabel("approach time, reset to grasp")
            ax.grid(alpha=0.3)
        row[0].set_ylabel(f"{name.upper()} distance")
        row[0].legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    return fig, reductions


def _save(fig, out: Path) -> None:
    import matplotlib.pyplot as plt

    with out.open("xb") as f:  # never overwrite
        fig.savefig(f, dpi=120, format="png")
    plt.close(fig)


def write_figures(dirs: list[Path], out_dir: Path, approach_episodes: str = "successful") -> dict[str, list[str]]:
    """Write the figures that the dirs have data for into ``out_dir``; returns ``{file name: panel titles}``
    (``held_out.md``: its sections' runs)."""
    train_runs = [d for d in dirs if metrics_files(d)]
    held_out = {d: curves for d in train_runs if (curves := held_out_curves(d))}
    eval_files = sorted({f for d in dirs for f in [d / "eval.mcap", *d.rglob("eval.mcap")] if f.is_file()})
    if not train_runs and not eval_files:
        raise FileNotFoundError(f"no metrics*.mcap or eval.mcap in {', '.join(map(str, dirs))}")
    outputs = {"reward_curves.png": train_runs, "held_out_curves.png": held_out, "held_out.md": held_out,
               "distance_minimisation.png": eval_files,
               "distance_minimisation.json": eval_files}
    existing = [name for name, inputs in outputs.items() if inputs and (out_dir / name).exists()]
    if existing:
        raise FileExistsError(f"{out_dir} already holds {', '.join(existing)}; choose another --out-dir")
    out_dir.mkdir(parents=True, exist_ok=True)
    panels = {}
    if train_runs:
        fig = reward_figure(train_runs)
        panels["reward_curves.png"] = [ax.get_title() for ax in fig.axes]
        _save(fig, out_dir / "reward_curves.png")
    if held_out:
        fig = held_out_figure(held_out)
        panels["held_out_curves.png"] = [ax.get_title() for ax in fig.axes]
        _save(fig, out_dir / "held_out_curves.png")
        write_new(out_dir / "held_out.md", held_out_table(list(held_out)))
        panels["held_out.md"] = list(map(str, held_out))
    if eval_files:
        fig, reductions = distance_figure(eval_files, approach_episodes)
        panels["distance_minimisation.png"] = [ax.get_title() for ax in fig.axes]
        _save(fig, out_dir / "distance_minimisation.png")
        summary = {"relative_reduction": reductions, "approach_episodes": approach_episodes,
                   "eval_files": list(map(str, eval_files))}
        write_new(out_dir / "distance_minimisation.json", json.dumps(summary, indent=2))
    return panels


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="+", type=Path, help="training run dirs and/or dirs holding eval.mcap files")
    parser.add_argument("--out-dir", type=Path, default=Path("figures"))
    parser.add_argument("--approach-episodes", choices=sorted(APPROACH_EPISODES), default="successful",
                        help="Fig. 7's episodes: the §9 successes (the paper's) or every grasped one")  # fmt: skip
    args = parser.parse_args(argv)
    for name, titles in write_figures(args.dirs, args.out_dir, args.approach_episodes).items():
        print(f"wrote {args.out_dir / name}: {'runs' if name.endswith('.md') else 'panels'} {', '.join(titles)}")


if __name__ == "__main__":
    main()
