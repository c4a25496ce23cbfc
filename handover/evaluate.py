"""Evaluate a receiver policy: ``python -m handover.evaluate checkpoint=<path> [object=...] [episodes=100]``.

``policy=scripted`` evaluates the hand-written receiver (:mod:`handover.scripted`) instead of a
checkpoint. The policy acts deterministically (the actor's mean; ``actions=sampled``: drawn from its
distribution, as in the training rollouts) in ``min(episodes, max_worlds)`` worlds; world ``w``
contributes its first ``episodes // worlds`` (+1 for the first ``episodes % worlds`` worlds) episodes,
each classified by :func:`handover.evaluation.classify_episode` (TASK.md §10, docs/evaluation.md).
The output dir (the Hydra run dir) gets ``eval.json`` (counts, percentages, 95 %
Wilson intervals, thresholds, per-episode records), ``eval.md`` (the table), ``eval.mcap`` (channel
``episodes``: one row per episode; channel ``distances``: per step, of every world in an evaluated
episode, ``grasped``, the receiver-hand sensors touching the object, the giver-object contact force
and the total / translation / rotation of d(hand, grasp) and d(grasp, target))
and, with ``record=N``, ``recording/recording.usdc`` (:mod:`handover.recording`). Existing files are
never overwritten.
"""

from __future__ import annotations

import json
import logging
from dataclasses import asdict
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.utils import to_absolute_path
from omegaconf import DictConfig, OmegaConf

from handover.evaluation import (
    DISTANCE_FRAMES,
    DISTANCE_PARTS,
    EpisodeTracker,
    Thresholds,
    classify_episode,
    markdown_table,
    run_episodes,
    summarize,
)
from handover.logging import flatten

log = logging.getLogger(__name__)


def _checkpoint_file(cfg: DictConfig) -> Path:
    """The checkpoint file of ``cfg.checkpoint`` (a run dir: its latest ``model_<it>.pt``)."""
    from handover.runner import resolve_checkpoint

    if cfg.checkpoint is None:
        raise ValueError("policy=checkpoint needs checkpoint=<run dir or model_<it>.pt> (or use policy=scripted)")
    return resolve_checkpoint(to_absolute_path(str(cfg.checkpoint)))


def _checkpoint_policy(cfg: DictConfig, path: Path, env, device: str):
    """The actor of checkpoint ``path`` acting as ``cfg.actions`` says; refuses one that does not fit the env and
    agent config."""
    from handover.runner import acting_runner

    runner = acting_runner(cfg.agent, env, device)
    runner.load(str(path))  # CheckpointMismatchError names the tensors of another obs size
    log.info("policy: %s (iteration %s), actions %s", path, runner.current_learning_iteration, cfg.actions)
    policy = runner.get_inference_policy(device)
    sampled = cfg.actions == "sampled"
    return lambda obs: policy(obs.to(device), stochastic_output=sampled).to(env.device)


TRAINING_ONLY_TASK_KEYS = ("success_counts_as_timeout", "log_interval")
"""``task`` keys that change what training sees (bootstrapping, logging), never what an actor does."""


def differences_from_training(cfg: DictConfig, checkpoint: Path) -> dict[str, list]:
    """The ``task`` and ``scene`` values this evaluation has unlike the run that wrote ``checkpoint``, by its
    ``.hydra/config.yaml`` (none without one): ``{"task.grasp_end_inset": [trained, evaluated]}``. Keys the run's
    config has not (added since) are left out. Such a difference may be the point of an evaluation, so it is
    reported, not refused."""
    trained_file = checkpoint.parent / ".hydra" / "config.yaml"
    if not trained_file.is_file():
        return {}
    trained = OmegaConf.load(trained_file)
    differences = {}
    for group in ("task", "scene"):
        was = flatten(OmegaConf.to_container(trained[group], resolve=True), ".") if group in trained else {}
        now = flatten(OmegaConf.to_container(cfg[group], resolve=True), ".")
        for key in sorted(set(was) & set(now)):
            if was[key] != now[key] and not (group == "task" and key in TRAINING_ONLY_TASK_KEYS):
                differences[f"{group}.{key}"] = [was[key], now[key]]
    return differences


def _scripted_policy(cfg: DictConfig, env):
    """The scripted receiver of ``cfg.scripted`` as a policy of the observations."""
    from handover.scripted import ScriptedPolicy, receiver_from_config

    policy = ScriptedPolicy(env, receiver_from_config(cfg))
    return lambda obs: policy(obs["policy"])


EVAL_FILES = ("eval.json", "eval.md", "eval.mcap")
ACTIONS = ("mean", "sampled")
"""How a checkpoint's actor acts: its mean, or drawn from its Gaussian (the training rollouts' way)."""


def write_new(path: Path, text: str) -> None:
    """Write ``text`` to a new file; an existing ``path`` raises FileExistsError (nothing is overwritten)."""
    with path.open("x") as f:
        f.write(text)


def run_evaluation(cfg: DictConfig, run_dir: Path) -> dict:
    """Build the env and the policy, run the evaluated episodes, write the eval files; returns the summary."""
    import torch
    import warp as wp

    from handover.logging import McapFile, run_metadata
    from handover.task import make_env

    if cfg.policy not in ("checkpoint", "scripted"):
        raise ValueError(f"policy must be checkpoint or scripted, got {cfg.policy!r}")
    if cfg.actions not in ACTIONS:
        raise ValueError(f"actions must be one of {', '.join(ACTIONS)}, got {cfg.actions!r}")
    if cfg.policy == "scripted" and cfg.actions != "mean":
        raise ValueError(f"actions={cfg.actions} needs policy=checkpoint: the scripted receiver has no distribution")
    if cfg.episodes < 1 or cfg.max_worlds < 1:
        raise ValueError(f"episodes={cfg.episodes} and max_worlds={cfg.max_worlds} must be >= 1")
    worlds = min(int(cfg.episodes), int(cfg.max_worlds))
    if not 0 <= cfg.record <= worlds:
        raise ValueError(f"record={cfg.record}: worlds to record, 0..{worlds} (the evaluated worlds)")
    existing = [name for name in EVAL_FILES if (run_dir / name).exists()]
    if existing:
        raise FileExistsError(f"{run_dir} already holds {', '.join(existing)}; evaluate into a new directory")
    if str(cfg.sim.device).startswith("cuda") and not wp.is_cuda_available():
        log.warning("no CUDA device: sim.device=%s falls back to cpu", cfg.sim.device)
        cfg.sim.device = "cpu"
    cfg.sim.num_envs = worlds
    thresholds = Thresholds(**cfg.thresholds)
    torch.manual_seed(cfg.seed)
    env = make_env(cfg)
    device = cfg.device or str(env.device)
    if cfg.policy == "scripted":
        act, differences = _scripted_policy(cfg, env), {}
    else:
        checkpoint = _checkpoint_file(cfg)
        act, differences = _checkpoint_policy(cfg, checkpoint, env, device), differences_from_training(cfg, checkpoint)
    for key, (trained, evaluated) in differences.items():
        log.warning("%s: the checkpoint was trained with %r, this evaluation has %r", key, trained, evaluated)

    bodies, views = env.scene.torch_views(), env.task_views()
    recorder = None
    if cfg.record:
        from handover.recording import BodyRecorder

        recorder = BodyRecorder(env.scene, int(cfg.record))
    distance_rows = []

    def observe(step: int, tracker: EpisodeTracker) -> None:
        """Per-step outputs of the worlds in an evaluated episode (``t``: steps taken in it, 0 = reset state)."""
        measured = tracker.pending
        if recorder is not None:
            recorder.add(step, bodies["body_q"], measured)
        worlds_now = torch.nonzero(measured).flatten()
        if len(worlds_now):
            row = {"step": step, "world": worlds_now, "episode": tracker.count[worlds_now],
                   "t": tracker.steps[worlds_now], "grasped": views["grasped"][worlds_now].bool(),
                   "receiver_contacts": views["contact"][worlds_now].sum(1),
                   "giver_object_force": bodies["giver_object_force"][worlds_now]}  # fmt: skip
            for frame in DISTANCE_FRAMES:
                d = views[f"{frame}_distance"][worlds_now].cpu().numpy()
                row.update({f"{frame}_{part}": d[:, c] for c, part in enumerate(DISTANCE_PARTS)})
            distance_rows.append(row)

    gamma = float(cfg.agent.algorithm.gamma)
    records = run_episodes(env, act, int(cfg.episodes), thresholds, gamma, observe)
    summary = summarize(records, thresholds)
    summary["config"] = {"policy": cfg.policy, "checkpoint": cfg.checkpoint, "actions": cfg.actions,
                         "object": cfg.object.name, "perturbation": cfg.perturbation.name,
                         "reward": cfg.reward.distance, "seed": cfg.seed,
                         "episode_length": env.max_episode_length, "worlds": worlds,
                         "speed_window_steps": thresholds.window_steps(env.cfg.sim.control_dt),
                         "gamma": gamma, "differs_from_training": differences,
                         # the centre of the giver box: the records' giver_palm_start are read against it
                         "giver_home_palm": list(env.bank.home_palm)}  # fmt: skip
    summary["episode_records"] = [{**asdict(r), "outcome": classify_episode(r, thresholds)} for r in records]
    run_dir.mkdir(parents=True, exist_ok=True)
    write_new(run_dir / "eval.json", json.dumps(summary, indent=2))
    title = f"Evaluation: {cfg.policy} on {cfg.object.name}, perturbation {cfg.perturbation.name}"
    if cfg.actions == "sampled":
        title += ", actions sampled"
    table = markdown_table(summary, title)
    if differences:
        table += "\nEvaluated unlike the checkpoint's training: " + ", ".join(
            f"`{key}` {trained!r} → {evaluated!r}" for key, (trained, evaluated) in differences.items()) + ".\n"
    write_new(run_dir / "eval.md", table)
    metadata = {**run_metadata(), "config": {"yaml": OmegaConf.to_yaml(cfg, resolve=True)}}
    with McapFile(run_dir / "eval.mcap", metadata=metadata) as mcap:
        mcap.write_rows("episodes", summary["episode_records"])
        mcap.write_rows("distances", distance_rows)
    if recorder is not None:
        path = recorder.write(run_dir / "recording", cfg.object.name, env.cfg.sim.control_dt,
                              summary["episode_records"])  # fmt: skip
        log.info("recording of %d world(s): %s", cfg.record, path)
    print(table)
    return summary


@hydra.main(version_base="1.3", config_path="../conf", config_name="evaluate")
def main(cfg: DictConfig) -> None:
    run_evaluation(cfg, Path(HydraConfig.get().runtime.output_dir))


if __name__ == "__main__":
    main()
