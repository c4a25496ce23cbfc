"""The paper's Tables I-III, regenerated: ``python -m handover.tables runs=[<run dir>,...] [episodes=1000]``.

Every run (a training run dir: its latest checkpoint, and the ``sim``, ``scene``, ``task``, ``agent``
and ``reward`` groups of its resolved config, from its metrics file) is evaluated by
:func:`handover.evaluate.run_evaluation` on every ``objects`` x ``perturbations`` cell into
``<out>/<k>_<run name>/<object>-<perturbation>/``. ``tables.md`` and ``tables.json`` then give, in the
paper's layout, Succ., Ind., Total Succ. (with its 95 % Wilson interval) and Fail per agent and object:

- Table I: prism, static giver; Table II: short prism, cylinder, short cylinder, static giver;
  Table III: all four objects, moving giver;
- rows grouped by reward type (``reward.distance``), the paper's row first
  (:mod:`handover.paper_results`), then one row per run of that type.

``python -m handover.tables merge=[<tables dir>,...]`` evaluates nothing: it joins the ``tables.json`` of
earlier calls (say one per run, run side by side on one GPU) into one ``tables.md`` and ``tables.json``.

``<out>`` is the Hydra run dir (a new one per call); nothing existing is overwritten.
"""

from __future__ import annotations

import json
import logging
import os
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.utils import to_absolute_path
from omegaconf import DictConfig, OmegaConf

from handover import paper_results
from handover.sim.config import group_preset

log = logging.getLogger(__name__)

TABLES = (
    ("Table I", "none", ("prism",)),
    ("Table II", "none", ("short_prism", "cylinder", "short_cylinder")),
    ("Table III", "moving_giver", ("prism", "short_prism", "cylinder", "short_cylinder")),
)
"""(name, perturbation, objects) in the paper's layout."""
RUN_GROUPS = ("sim", "scene", "task", "agent", "reward")
"""Config groups an evaluation takes from the run it evaluates (what the checkpoint was trained with)."""
COLUMNS = ("Succ.", "Ind.", "Total Succ.", "Fail")


def load_run(run_dir: Path) -> DictConfig:
    """The resolved training config of ``run_dir`` (the ``config`` record of its first metrics file)."""
    from handover.report import training_config

    config = training_config(run_dir)
    if not all(group in config for group in RUN_GROUPS):
        raise ValueError(f"{run_dir}: not a training run dir (no metrics*.mcap with a config holding "
                         f"{', '.join(RUN_GROUPS)})")  # fmt: skip
    return OmegaConf.create(config)


def cell_config(cfg: DictConfig, run_dir: Path, run: DictConfig, obj: str, perturbation: str) -> DictConfig:
    """The evaluate config of one table cell: ``cfg``'s evaluation settings, the run's env and agent groups."""
    base = OmegaConf.masked_copy(cfg, [k for k in cfg if k not in ("runs", "merge", "objects", "perturbations")])
    cell = OmegaConf.merge(base, {group: run[group] for group in RUN_GROUPS})
    cell.sim.device = cfg.sim.device  # where this evaluation runs, not where the run trained
    cell.object, cell.perturbation = group_preset("object", obj), group_preset("perturbation", perturbation)
    cell.policy, cell.checkpoint = "checkpoint", str(run_dir)
    return cell


def paper_row(reward: str, perturbation: str, objects: tuple[str, ...]) -> list[str]:
    cells = paper_results.TABLES.get(perturbation, {}).get(reward, {})
    return [str(v) if obj in cells else "—" for obj in objects for v in cells.get(obj, (None,) * 4)]


def our_row(summary: dict | None) -> list[str]:
    if summary is None:
        return ["—"] * 4
    rows = summary["outcomes"]
    low, high = rows["total_success"]["ci95_percent"]
    total = f"{rows['total_success']['percent']:.1f} ({low:.1f}-{high:.1f})"
    return [f"{rows['success']['percent']:.1f}", f"{rows['indetermination']['percent']:.1f}", total,
            f"{rows['fail']['percent']:.1f}"]  # fmt: skip


def markdown_tables(runs: list[dict], results: dict, thresholds: dict) -> str:
    """Tables I-III; ``runs``: ``{"name", "reward"}`` each; ``results[(name, object, perturbation)]``: summaries."""
    lines = ["# The paper's Tables I-III, regenerated", "",
             "Percent of episodes; ours: Total Succ. with its 95 % Wilson interval, n = episodes per cell. "
             "Paper: 100 episodes per cell (Tables I-III of the paper).", "",
             "Thresholds: " + ", ".join(f"{k} = {v}" for k, v in thresholds.items()), ""]  # fmt: skip
    rewards = sorted({run["reward"] for run in runs})
    for title, perturbation, objects in TABLES:
        lines += [f"## {title}: {', '.join(objects)}; perturbation {perturbation}", ""]
        header = ["Agent"] + [f"{obj} {c}" if len(objects) > 1 else c for obj in objects for c in COLUMNS]
        lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        for reward in rewards:
            if reward in paper_results.TABLES[perturbation]:
                lines.append("| " + " | ".join([f"{reward.upper()} (paper)", *paper_row(reward, perturbation,
                                                                                       objects)]) + " |")  # fmt: skip
            for run in (r for r in runs if r["reward"] == reward):
                cells = [results.get((run["name"], obj, perturbation)) for obj in objects]
                n = sorted({s["episodes"] for s in cells if s})
                label = f"{reward.upper()} {run['name']} (n = {', '.join(map(str, n)) or '—'})"
                lines.append("| " + " | ".join([label, *(v for s in cells for v in our_row(s))]) + " |")
        lines.append("")
    return "\n".join(lines)


def run_tables(cfg: DictConfig, out_dir: Path) -> dict:
    """Evaluate every run on every cell into ``out_dir``; write ``tables.md`` and ``tables.json`` (returned)."""
    from handover.evaluate import run_evaluation

    run_dirs = [Path(to_absolute_path(str(r))) for r in cfg.runs]
    if not run_dirs:
        raise ValueError("runs=[...] needs at least one training run dir")
    _refuse_existing(out_dir)
    trained = {str(d): load_run(d) for d in run_dirs}  # each run's config, read once
    runs = [{"name": f"{k}_{d.name}", "dir": str(d), "reward": str(trained[str(d)].reward.distance)}
            for k, d in enumerate(run_dirs)]  # fmt: skip
    cells = [(run, obj, pert) for run in runs for pert in cfg.perturbations for obj in cfg.objects]
    configs = [cell_config(cfg, Path(run["dir"]), trained[run["dir"]], obj, pert) for run, obj, pert in cells]
    results = {}
    for (run, obj, pert), cell in zip(cells, configs, strict=True):  # all configs checked before the first one runs
        log.info("evaluating %s on %s, perturbation %s", run["name"], obj, pert)
        results[(run["name"], obj, pert)] = run_evaluation(cell, out_dir / run["name"] / f"{obj}-{pert}")
    cells = [{"run": name, "object": obj, "perturbation": pert, "eval_dir": f"{name}/{obj}-{pert}",
              "episodes": s["episodes"], "outcomes": s["outcomes"], "endings": s["endings"]}
             for (name, obj, pert), s in results.items()]  # fmt: skip
    return write_tables(out_dir, runs, cells, OmegaConf.to_container(cfg.thresholds))


def merge_tables(table_dirs: list[Path], out_dir: Path) -> dict:
    """Join the ``tables.json`` of earlier calls into one ``tables.md`` and ``tables.json`` (returned)."""
    if not table_dirs:
        raise ValueError("merge=[...] needs at least one tables dir")
    _refuse_existing(out_dir)
    documents = []
    for d in table_dirs:
        if not (d / "tables.json").is_file():
            raise ValueError(f"{d}: not a tables dir (no tables.json)")
        documents.append(json.loads((d / "tables.json").read_text()))
    thresholds = documents[0]["thresholds"]
    for d, doc in zip(table_dirs, documents, strict=True):
        if doc["thresholds"] != thresholds:
            raise ValueError(f"{d}: thresholds {doc['thresholds']} differ from {table_dirs[0]}'s {thresholds}")
    runs = [run for doc in documents for run in doc["runs"]]
    names = [run["name"] for run in runs]
    if len(set(names)) < len(names):
        raise ValueError(f"run names repeat across the tables dirs ({', '.join(names)}); "
                         "give the runs distinct dir names")
    # each cell's eval.* stay where they are; relative paths keep the dirs movable together
    cells = [{**cell, "eval_dir": os.path.relpath(d / cell["eval_dir"], out_dir)}
             for d, doc in zip(table_dirs, documents, strict=True) for cell in doc["cells"]]  # fmt: skip
    return write_tables(out_dir, runs, cells, thresholds, merged_from=[str(d) for d in table_dirs])


def write_tables(out_dir: Path, runs: list[dict], cells: list[dict], thresholds: dict, **extra) -> dict:
    """``tables.md`` and ``tables.json`` (returned) from the runs and their cells' summaries."""
    from handover.evaluate import write_new

    results = {(c["run"], c["object"], c["perturbation"]): c for c in cells}
    table = markdown_tables(runs, results, thresholds)
    document = {"runs": runs, "thresholds": thresholds, "paper": paper_results.TABLES, **extra, "cells": cells}
    out_dir.mkdir(parents=True, exist_ok=True)
    write_new(out_dir / "tables.md", table)
    write_new(out_dir / "tables.json", json.dumps(document, indent=2))
    print(table)
    return document


def _refuse_existing(out_dir: Path) -> None:
    for name in ("tables.md", "tables.json"):
        if (out_dir / name).exists():
            raise FileExistsError(f"{out_dir / name} exists; write the tables into a new directory")


@hydra.main(version_base="1.3", config_path="../conf", config_name="tables")
def main(cfg: DictConfig) -> None:
    out_dir = Path(HydraConfig.get().runtime.output_dir)
    if cfg.merge and not OmegaConf.is_missing(cfg, "runs"):
        raise ValueError(f"give runs=[...] (evaluate) or merge=[...] (join), not both: runs={list(cfg.runs)}")
    if cfg.merge:
        merge_tables([Path(to_absolute_path(str(d))) for d in cfg.merge], out_dir)
    else:
        run_tables(cfg, out_dir)


if __name__ == "__main__":
    main()
