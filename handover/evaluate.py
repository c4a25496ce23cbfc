"""Evaluate a receiver policy: ``python -m handover.evaluate checkpoint=<path> [object=...] [episodes=100]``.

``policy=scripted`` evaluates the hand-written receiver (:mod:`handover.scripted`) instead of a
checkpoint. The policy acts deterministically (the actor's mean) in ``min(episodes, max_worlds)``
worlds, and each world's first episode is classified by :func:`handover.evaluation.classify_episode`
(TASK.md §10, docs/evaluation.md). The Hydra run dir gets ``eval.json`` (counts, percentages, 95 %
Wilson intervals, thresholds, per-episode records), ``eval.md`` (the table) and ``eval.mcap``
(channel ``episodes``: one row per episode; channel ``distances``: per step, each world's
d(grasp, target) total / translation / rotation while its first episode runs).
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

from handover.evaluation import EpisodeTracker, Thresholds, classify_episode, markdown_table, summarize

log = logging.getLogger(__name__)


def _checkpoint_policy(cfg: DictConfig, env, device: str):
    """The deterministic actor of the checkpoint; refuses one that does not fit the env and agent config."""
    from handover.runner import HandoverRunner, resolve_checkpoint, runner_config

    if cfg.checkpoint is None:
        raise ValueError("policy=checkpoint needs checkpoint=<run dir or model_<it>.pt> (or use policy=scripted)")
    path = resolve_checkpoint(to_absolute_path(str(cfg.checkpoint)))
    train_cfg = runner_config(OmegaConf.create({"agent": cfg.agent, "save_interval": 0}),
                              env_steps_per_iteration=env.num_envs, metrics_file="unused.mcap")  # fmt: skip
    runner = HandoverRunner(env, train_cfg, None, device)  # no log dir: writes nothing
    runner.load(str(path))  # CheckpointMismatchError names the tensors of another obs size
    log.info("policy: %s (iteration %s)", path, runner.current_learning_iteration)
    policy = runner.get_inference_policy(device)
    return lambda obs: policy(obs.to(device)).to(env.device)  # MLPModel: the mean unless asked to sample


def _scripted_policy(env):
    """The scripted receiver as a policy of the observations (it keeps per-world phases)."""
    from handover.scripted import ScriptedPolicy

    policy = ScriptedPolicy(env)
    return (lambda obs: policy(obs["policy"])), policy.restart


def run_evaluation(cfg: DictConfig, run_dir: Path) -> dict:
    """Build the env and the policy, run every world's first episode, write the eval files; returns the summary."""
    import torch
    import warp as wp

    from handover.logging import McapFile, run_metadata
    from handover.task import make_env

    if cfg.policy not in ("checkpoint", "scripted"):
        raise ValueError(f"policy must be checkpoint or scripted, got {cfg.policy!r}")
    if cfg.episodes < 1 or cfg.episodes > cfg.max_worlds:
        raise ValueError(f"episodes={cfg.episodes}: one episode per world, so 1..max_worlds={cfg.max_worlds}")
    if str(cfg.sim.device).startswith("cuda") and not wp.is_cuda_available():
        log.warning("no CUDA device: sim.device=%s falls back to cpu", cfg.sim.device)
        cfg.sim.device = "cpu"
    cfg.sim.num_envs = int(cfg.episodes)
    thresholds = Thresholds(**cfg.thresholds)
    torch.manual_seed(cfg.seed)
    env = make_env(cfg)
    device = cfg.device or str(env.device)
    on_dones = None
    if cfg.policy == "scripted":
        act, on_dones = _scripted_policy(env)
    else:
        act = _checkpoint_policy(cfg, env, device)

    scene = env.scene
    bodies, views = scene.torch_views(), env.task_views()
    obj, palm = scene.object_body, scene.giver.palm_body
    tracker = EpisodeTracker(env.num_envs, env.cfg.sim.control_dt, thresholds, env.device)
    obs = env.reset()
    tracker.start(bodies["body_q"][:, obj, :3], bodies["body_q"][:, palm])
    distance_rows = []
    with torch.inference_mode():
        for step in range(env.max_episode_length):
            obs, _, dones, _ = env.step(act(obs))
            live = tracker.update(step, dones, views["outcome"], bodies["body_q"][:, obj, :3],
                                  bodies["body_q"][:, palm], bodies["giver_object_force"],
                                  bodies["overflow_count"])  # fmt: skip
            if on_dones is not None:
                on_dones(dones)
            d = views["target_distance"].cpu().numpy()
            worlds = torch.nonzero(live).flatten().tolist()
            if worlds:
                distance_rows.append({"step": step, "world": worlds, "d": d[worlds, 0], "translation": d[worlds, 1],
                                      "rotation": d[worlds, 2]})  # fmt: skip
            if not bool(tracker.pending.any()):
                break

    records = tracker.records()
    summary = summarize(records, thresholds)
    summary["config"] = {"policy": cfg.policy, "checkpoint": cfg.checkpoint, "object": cfg.object.name,
                         "perturbation": cfg.perturbation.name, "reward": cfg.reward.distance, "seed": cfg.seed,
                         "episode_length": env.max_episode_length}  # fmt: skip
    summary["episode_records"] = [{**asdict(r), "outcome": classify_episode(r, thresholds)} for r in records]
    (run_dir / "eval.json").write_text(json.dumps(summary, indent=2))
    title = f"Evaluation: {cfg.policy} on {cfg.object.name}, perturbation {cfg.perturbation.name}"
    table = markdown_table(summary, title)
    (run_dir / "eval.md").write_text(table)
    metadata = {**run_metadata(), "config": {"yaml": OmegaConf.to_yaml(cfg, resolve=True)}}
    with McapFile(run_dir / "eval.mcap", metadata=metadata) as mcap:
        mcap.write_rows("episodes", summary["episode_records"])
        mcap.write_rows("distances", distance_rows)
    print(table)
    return summary


@hydra.main(version_base="1.3", config_path="../conf", config_name="evaluate")
def main(cfg: DictConfig) -> None:
    run_evaluation(cfg, Path(HydraConfig.get().runtime.output_dir))


if __name__ == "__main__":
    main()
