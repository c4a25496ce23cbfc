"""Evaluation outcomes (TASK.md §10): per-episode measurements, the classifier and the statistics.

:class:`EpisodeTracker` measures, per world and over its first ``quota`` episodes, what the anomaly rules
need; :func:`classify_episode` turns one :class:`EpisodeRecord` into ``success``, ``indetermination``
or ``fail`` from :class:`Thresholds` alone (a pure function, tested on constructed episodes).

Anomalies, all measured on control steps at which the giver still touches the object (giver-object
contact force > ``contact_force``, the last physics substep's contacts):

- **interpenetration**: the object's speed *in the giver palm frame* (displacement of the object centre
  expressed in the palm frame over ``speed_window``, divided by it). A held object moves with the palm;
  an object that is pulled through the giver's fingers moves fast relative to them while still touching.
- **snatch**: the object's world speed (displacement of its centre over the same window) while the
  giver touches it.
- **overflow**: any physics step of the episode whose contact or constraint buffers overflowed
  (``HandoverScene.overflow_count``).

The ending step itself is not measured (the env has already reset that world's bodies); a success
step has no giver contact by definition, so no success anomaly is missed by that.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass

import torch

from handover.kernels import episode as ek

OUTCOMES = ("success", "indetermination", "fail")

SPEED_QUANTILES = {"median": 0.5, "p90": 0.9, "p99": 0.99, "max": 1.0}
"""The quantiles of the §9 successes' largest speed in the giver palm frame that the summary reports: how close
the handovers come to ``interpenetration_speed`` (a threshold on a narrow spread shifts the rate a lot)."""


DISTANCE_FRAMES = ("hand", "target")
"""Per-step distances logged: d(hand frame, grasp frame), the approach (paper Fig. 7), and d(grasp frame,
manipulation target), the carry after the grasp."""
DISTANCE_PARTS = ("total", "translation", "rotation")


@dataclass(frozen=True, kw_only=True)
class Thresholds:
    """Anomaly thresholds (``conf/evaluate.yaml`` ``thresholds``), reported with every result."""

    interpenetration_speed: float = 0.5
    """[m/s] object speed in the giver palm frame, while touching the giver, above which it went through."""
    snatch_speed: float = 1.0
    """[m/s] object world speed, while touching the giver, above which it was snatched unphysically."""
    contact_force: float = 0.0
    """[N] giver-object force above which the giver counts as touching (§9 release: 0)."""
    speed_window: float = 0.1
    """[s] both speeds are displacements over this window (whole control steps, at least one) divided by
    it: the 0.25 g object rattles in the grip by about 1 cm per control step, which a one-step finite
    difference reads as 1-3 m/s although the object goes nowhere (docs/evaluation.md)."""

    def window_steps(self, control_dt: float) -> int:
        """``speed_window`` in whole control steps of ``control_dt`` [s], at least one."""
        return ek.window_steps(self.speed_window, control_dt)


@dataclass(frozen=True, kw_only=True)
class EpisodeRecord:
    """Measurements of one episode (episode ``episode`` of world ``world``)."""

    world: int
    episode: int = 0
    outcome_bits: int
    """``handover.kernels.episode.OUTCOME_*`` bits of the ending step (0: did not end)."""
    length: int
    max_speed_in_giver_frame: float = 0.0
    """[m/s] while touching the giver."""
    max_speed_touching_giver: float = 0.0
    """[m/s] world speed while touching the giver."""
    overflow_steps: int = 0
    """Physics steps with overflowed contact/constraint buffers."""
    episode_return: float = 0.0
    """Sum of the env's rewards over the episode, its ending step included (the evaluated reward config)."""
    discounted_return: float = 0.0
    """Σₜ γᵗ rₜ over the same rewards (t = 0: the first step's): what PPO maximises from the reset state."""
    grasp_step: int = -1
    """Control steps taken when the grasp flag first held (-1: no grasp before the ending step)."""
    return_after_grasp: float = 0.0
    """Σₜ γᵗ rₖ₊ₜ over the rewards after that grasp state k: the value the reward gives the grasped state."""
    at_target_touching_giver: bool = False
    """On the last measured step the grasp frame was within the §9 success distance of the target while the
    giver still touched the object: only the release was missing."""
    giver_palm_start: tuple[float, ...] = ()
    """The giver palm's pose after the episode's reset (world frame; x, y, z, then quaternion x, y, z, w): the
    sampled giver pose of TASK.md §3, the object rigid in its hand. Failures can be read against it."""


def anomalies(record: EpisodeRecord, thresholds: Thresholds) -> list[str]:
    """Names of the anomalies of ``record`` (empty: none)."""
    found = []
    if record.max_speed_in_giver_frame > thresholds.interpenetration_speed:
        found.append("interpenetration")
    if record.max_speed_touching_giver > thresholds.snatch_speed:
        found.append("snatch")
    if record.overflow_steps > 0:
        found.append("overflow")
    return found


def classify_episode(record: EpisodeRecord, thresholds: Thresholds) -> str:
    """``success`` (§9 success, no anomaly), ``indetermination`` (§9 success with an anomaly) or ``fail``.

    Everything that is not a §9 success is a fail: drop, time-out, the other §9 fails, a non-finite
    state, or an episode that did not end.
    """
    if not record.outcome_bits & ek.OUTCOME_SUCCESS:
        return "fail"
    return "indetermination" if anomalies(record, thresholds) else "success"


def fail_reason(record: EpisodeRecord) -> str:
    """The §9 ending of a non-success episode, for the report; a drop or time-out after the grasp held is
    ``drop_after_grasp`` / ``timeout_after_grasp`` (the ways a grasped handover fails), and a time-out with the
    object held at the target, the giver still touching it, ``timeout_giver_touching``."""
    bits = record.outcome_bits
    for name, bit in (("drop", ek.OUTCOME_DROP), ("tool_low", ek.OUTCOME_TOOL_LOW),
                      ("tool_fast", ek.OUTCOME_TOOL_FAST), ("receiver_ground", ek.OUTCOME_RECEIVER_GROUND),
                      ("object_lost", ek.OUTCOME_OBJECT_LOST),
                      ("nonfinite", ek.OUTCOME_NONFINITE), ("timeout", ek.OUTCOME_TIMEOUT)):  # fmt: skip
        if bits & bit:
            grasped = name in ("drop", "timeout") and bits & ek.OUTCOME_GRASPED
            if grasped and name == "timeout" and record.at_target_touching_giver:
                return "timeout_giver_touching"
            return f"{name}_after_grasp" if grasped else name
    return "success" if bits & ek.OUTCOME_SUCCESS else "not_ended"


def wilson_interval(count: int, total: int, z: float = 1.959964) -> tuple[float, float]:
    """95 % Wilson score interval of a proportion ``count / total`` (``(0, 1)`` without episodes)."""
    if total == 0:
        return 0.0, 1.0
    p = count / total
    centre = (p + z * z / (2 * total)) / (1 + z * z / total)
    half = z * math.sqrt(p * (1 - p) / total + z * z / (4 * total * total)) / (1 + z * z / total)
    # the bounds at 0 and n are exactly 0 and 1; rounding would put them a hair inside
    low = 0.0 if count == 0 else max(0.0, centre - half)
    high = 1.0 if count == total else min(1.0, centre + half)
    return low, high


def summarize(records: list[EpisodeRecord], thresholds: Thresholds) -> dict:
    """Counts, percentages and Wilson intervals of the outcomes (and of total success), the endings with their
    mean episode returns, the anomalies of the successes, the quantiles of their largest speed in the giver palm
    frame (``SPEED_QUANTILES``) and the thresholds."""
    labels = [classify_episode(r, thresholds) for r in records]
    n = len(records)
    counts = {name: labels.count(name) for name in OUTCOMES}
    counts["total_success"] = counts["success"] + counts["indetermination"]
    outcomes = {}
    for name, count in counts.items():
        low, high = wilson_interval(count, n)
        outcomes[name] = {"count": count, "percent": 100.0 * count / n if n else 0.0,
                          "ci95_percent": [100.0 * low, 100.0 * high]}  # fmt: skip
    endings = [fail_reason(r) if label == "fail" else label for r, label in zip(records, labels, strict=True)]
    reasons = {key: endings.count(key) for key in dict.fromkeys(endings)}

    def mean_by_ending(field: str, grasped_only: bool = False) -> dict[str, float]:
        values: dict[str, list[float]] = {}
        for r, e in zip(records, endings, strict=True):
            if r.grasp_step >= 0 or not grasped_only:
                values.setdefault(e, []).append(getattr(r, field))
        return {key: sum(v) / len(v) for key, v in values.items()}

    successes = [r for r in records if r.outcome_bits & ek.OUTCOME_SUCCESS]
    anomaly_counts = {a: sum(a in anomalies(r, thresholds) for r in successes)
                      for a in ("interpenetration", "snatch", "overflow")}  # fmt: skip
    return {"episodes": n, "outcomes": outcomes, "endings": reasons,
            "mean_return_by_ending": mean_by_ending("episode_return"),
            "mean_discounted_return_by_ending": mean_by_ending("discounted_return"),
            "mean_return_after_grasp_by_ending": mean_by_ending("return_after_grasp", grasped_only=True),
            "anomalies_of_successes": anomaly_counts,
            "speed_in_giver_frame_of_successes": speed_quantiles([r.max_speed_in_giver_frame for r in successes]),
            "thresholds": asdict(thresholds)}  # fmt: skip


def speed_quantiles(speeds: list[float]) -> dict[str, float]:
    """``SPEED_QUANTILES`` of ``speeds`` (linear interpolation between order statistics); {} for none."""
    if not speeds:
        return {}
    levels = torch.tensor(list(SPEED_QUANTILES.values()), dtype=torch.float64)
    values = torch.quantile(torch.tensor(speeds, dtype=torch.float64), levels)
    return dict(zip(SPEED_QUANTILES, values.tolist(), strict=True))


def markdown_table(summary: dict, title: str) -> str:
    """The summary as a Markdown table (outcome, count, %, 95 % CI) with the thresholds below it."""
    lines = [f"# {title}", "", f"{summary['episodes']} episodes.", "",
             "| outcome | count | % | 95 % CI (Wilson) |", "|---|---|---|---|"]  # fmt: skip
    for name, row in summary["outcomes"].items():
        low, high = row["ci95_percent"]
        lines.append(f"| {name} | {row['count']} | {row['percent']:.1f} | {low:.1f}-{high:.1f} |")

    def means(key: str) -> str:
        return _joined({k: f"{v:.1f}" for k, v in sorted(summary[key].items())})

    speeds = _joined({k: f"{v:.3f}" for k, v in summary["speed_in_giver_frame_of_successes"].items()}) or "none"
    lines += ["", "Endings: " + _joined(dict(sorted(summary["endings"].items()))),
              "Mean episode return by ending: " + means("mean_return_by_ending"),
              "Mean discounted return by ending: " + means("mean_discounted_return_by_ending"),
              "Mean discounted return after the grasp by ending: " + means("mean_return_after_grasp_by_ending"),
              "Anomalies among §9 successes: " + _joined(summary["anomalies_of_successes"]),
              "Largest speed in the giver palm frame of §9 successes [m/s]: " + speeds,
              "Thresholds: " + _joined(summary["thresholds"], " = "), ""]  # fmt: skip
    return "\n".join(lines)


def _joined(values: dict, sep: str = " ") -> str:
    return ", ".join(f"{k}{sep}{v}" for k, v in values.items())


def _rotate_inverse(q_xyzw: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
    """R(q)ᵀ v for batches of unit quaternions (x, y, z, w) and vectors."""
    u, w = -q_xyzw[:, :3], q_xyzw[:, 3:4]
    t = 2.0 * torch.cross(u, v, dim=1)
    return v + w * t + torch.cross(u, t, dim=1)


class EpisodeTracker:
    """Per-world measurements of the first ``quota[w]`` episodes of every world ``w``, fed once per control step.

    Which episodes count is fixed before any is run (a world's first ``quota[w]``), so worlds whose
    episodes end sooner (successes, drops) contribute no more episodes than the others: the counted
    episodes are an unbiased sample of the env's episode distribution.

    Args:
        quota: Episodes to evaluate in each world, int64 shape (num_envs,).
        control_dt: [s] one control step.
        thresholds: Only ``contact_force`` is used here (what counts as touching).
        gamma: Discount factor of ``discounted_return`` and ``return_after_grasp`` (the agent's).
    """

    def __init__(self, quota: torch.Tensor, control_dt: float, thresholds: Thresholds, gamma: float) -> None:
        self.contact_force, self.quota, self.gamma = thresholds.contact_force, quota, gamma
        self.window_steps = thresholds.window_steps(control_dt)
        self.window = self.window_steps * control_dt
        n, slots, device = len(quota), int(quota.max()), quota.device
        self._slot = torch.arange(slots, device=device)
        # per (world, episode): the finished episodes' measurements
        self.outcome = torch.zeros(n, slots, dtype=torch.int64, device=device)
        self.length = torch.zeros(n, slots, dtype=torch.int64, device=device)
        self.max_in_giver = torch.zeros(n, slots, device=device)
        self.max_touching = torch.zeros(n, slots, device=device)
        self.overflow = torch.zeros(n, slots, dtype=torch.int64, device=device)
        self.episode_return = torch.zeros(n, slots, device=device)
        self.discounted_return = torch.zeros(n, slots, device=device)
        self.grasp_step = torch.zeros(n, slots, dtype=torch.int64, device=device)
        self.return_after_grasp = torch.zeros(n, slots, device=device)
        self.at_target_touching = torch.zeros(n, slots, dtype=torch.bool, device=device)
        self.palm_start = torch.zeros(n, slots, 7, device=device)
        # per world: the episode in progress
        self.count = torch.zeros(n, dtype=torch.int64, device=device)
        """Episodes of each world finished so far (the index of the one in progress)."""
        self.steps = torch.zeros(n, dtype=torch.int64, device=device)
        """Control steps taken in each world's episode in progress."""
        self._in_giver, self._touching = torch.zeros(n, device=device), torch.zeros(n, device=device)
        self._overflow = torch.zeros(n, dtype=torch.int64, device=device)
        self._return, self._discounted = torch.zeros(n, device=device), torch.zeros(n, device=device)
        self._grasp_step = torch.full((n,), -1, dtype=torch.int64, device=device)
        self._after_grasp = torch.zeros(n, device=device)
        self._at_target_touching = torch.zeros(n, dtype=torch.bool, device=device)
        self._palm_start = torch.zeros(n, 7, device=device)
        # the last window_steps object centres (world, giver palm frame); row _oldest is window_steps old
        self._history = torch.zeros(2, self.window_steps, n, 3, device=device)
        self._oldest = 0

    @property
    def pending(self) -> torch.Tensor:
        """Worlds whose episode in progress is one to evaluate."""
        return self.count < self.quota

    def start(self, object_p: torch.Tensor, palm: torch.Tensor) -> None:
        """The state after the reset: object centre (N, 3), giver palm (N, 7) (p, q xyzw), world frame."""
        self._history[:] = torch.stack([object_p, _rotate_inverse(palm[:, 3:], object_p - palm[:, :3])])[:, None]
        self._palm_start.copy_(palm)

    def update(self, dones: torch.Tensor, outcome: torch.Tensor, object_p: torch.Tensor, palm: torch.Tensor,
               giver_force: torch.Tensor, overflow_count: torch.Tensor, reward: torch.Tensor,
               grasp_step: torch.Tensor, at_target: torch.Tensor) -> torch.Tensor:  # fmt: skip
        """Add one control step (values after ``env.step``, ``reward`` its rewards, ``grasp_step`` the env's
        step of the episode's first grasp, -1 before it, ``at_target`` whether the grasp frame is within the
        §9 success distance of the target); returns the mask of the worlds measured on it."""
        pending = self.pending
        ended = pending & (dones > 0)
        live = pending & ~ended  # the ended worlds' bodies are already reset
        now = torch.stack([object_p, _rotate_inverse(palm[:, 3:], object_p - palm[:, :3])])
        # an episode's first windows start at its reset state (shorter displacements, same divisor)
        speed, speed_in_giver = (now - self._history[:, self._oldest]).norm(dim=2) / self.window
        touching = live & (giver_force > self.contact_force)
        self._at_target_touching = torch.where(live, touching & at_target.bool(), self._at_target_touching)
        self._touching = torch.where(touching, self._touching.maximum(speed), self._touching)
        self._in_giver = torch.where(touching, self._in_giver.maximum(speed_in_giver), self._in_giver)
        # overflow_count is cumulative since the world's reset (and zeroed by it)
        self._overflow = torch.where(live, self._overflow.maximum(overflow_count.long()), self._overflow)
        reward = torch.where(pending, reward, 0.0)  # an ending step's reward is its episode's (RSL-RL)
        self._return += reward
        self._discounted += reward * self.gamma**self.steps
        discount_from_grasp = self.gamma ** (self.steps - self._grasp_step)
        self._after_grasp += torch.where(self._grasp_step >= 0, reward * discount_from_grasp, 0.0)
        self.steps += pending.long()
        self._grasp_step = torch.where(live, grasp_step.long(), self._grasp_step)
        slot = ended[:, None] & (self._slot[None, :] == self.count[:, None])  # no host sync
        for done, current in ((self.outcome, outcome.long()), *self._measurements()):
            done.copy_(torch.where(slot, current[:, None], done))
        self.palm_start.copy_(torch.where(slot[..., None], self._palm_start[:, None], self.palm_start))
        # the ended worlds start their next episode from the state these values already show
        self.count += ended.long()
        self._palm_start.copy_(torch.where(ended[:, None], palm, self._palm_start))
        for _, current in self._measurements():
            current.masked_fill_(ended, 0)
        self._grasp_step.masked_fill_(ended, -1)  # no grasp yet
        self._history[:, self._oldest] = now
        self._history = torch.where(ended[None, None, :, None], now[:, None], self._history)
        self._oldest = (self._oldest + 1) % self.window_steps
        return live

    def _measurements(self) -> tuple[tuple[torch.Tensor, torch.Tensor], ...]:
        """(finished episodes' (N, slots), episode in progress (N,)) of each measurement, in record order."""
        return ((self.length, self.steps), (self.max_in_giver, self._in_giver), (self.max_touching, self._touching),
                (self.overflow, self._overflow), (self.episode_return, self._return),
                (self.discounted_return, self._discounted), (self.grasp_step, self._grasp_step),
                (self.return_after_grasp, self._after_grasp),
                (self.at_target_touching, self._at_target_touching))  # fmt: skip

    def records(self) -> list[EpisodeRecord]:
        """One record per evaluated episode, by world then episode; one still pending has outcome 0 (a fail)
        and the measurements so far."""
        in_progress = self.pending[:, None] & (self._slot[None, :] == self.count[:, None])
        cols = [torch.where(in_progress, current[:, None], done).cpu().tolist()
                for done, current in ((self.outcome, torch.zeros_like(self.steps)), *self._measurements())]
        palm_start = torch.where(in_progress[..., None], self._palm_start[:, None], self.palm_start).cpu().tolist()
        return [EpisodeRecord(world=w, episode=k, outcome_bits=cols[0][w][k], length=cols[1][w][k],
                              max_speed_in_giver_frame=cols[2][w][k], max_speed_touching_giver=cols[3][w][k],
                              overflow_steps=cols[4][w][k], episode_return=cols[5][w][k],
                              discounted_return=cols[6][w][k], grasp_step=cols[7][w][k],
                              return_after_grasp=cols[8][w][k], at_target_touching_giver=cols[9][w][k],
                              giver_palm_start=tuple(palm_start[w][k]))
                for w, quota in enumerate(self.quota.tolist()) for k in range(quota)]  # fmt: skip


def episode_quota(episodes: int, worlds: int) -> torch.Tensor:
    """Episodes each world evaluates, fixed before any is run: ``episodes`` spread evenly over ``worlds``."""
    return episodes // worlds + (torch.arange(worlds) < episodes % worlds).long()


def run_episodes(
    env,
    act: Callable,
    episodes: int,
    thresholds: Thresholds,
    gamma: float,
    observe: Callable[[int, EpisodeTracker], None] | None = None,
) -> list[EpisodeRecord]:
    """Act with ``act`` (observations -> actions) in ``env`` (a :class:`~handover.task.env.HandoverEnv`) from
    :meth:`~handover.task.env.HandoverEnv.restart` until each world finished its :func:`episode_quota` of
    ``episodes``; returns their records, by world then episode.

    ``restart`` makes the episodes those of the env's seed alone: evaluating twice, or in a fresh env of the same
    config, runs the same episodes. ``observe(step, tracker)`` is called after the restart (step 0) and after
    every step on which some world is in an evaluated episode (``tracker.pending``).
    """
    bodies, views = env.scene.torch_views(), env.task_views()
    obj, palm = env.scene.object_body, env.scene.giver.palm_body
    quota = episode_quota(episodes, env.num_envs).to(env.device)
    tracker = EpisodeTracker(quota, env.cfg.sim.control_dt, thresholds, gamma)
    obs = env.restart()
    tracker.start(bodies["body_q"][:, obj, :3], bodies["body_q"][:, palm])
    if observe is not None:
        observe(0, tracker)
    success_distance = env.cfg.task.success_distance
    with torch.inference_mode():
        # every episode ends by its time-out, so the world with the largest quota finishes in this many steps
        for step in range(1, int(quota.max()) * env.max_episode_length + 1):
            obs, rewards, dones, _ = env.step(act(obs))
            tracker.update(dones, views["outcome"], bodies["body_q"][:, obj, :3], bodies["body_q"][:, palm],
                           bodies["giver_object_force"], bodies["overflow_count"], rewards,
                           views["grasp_step"], views["target_distance"][:, 1] < success_distance)  # fmt: skip
            if not bool(tracker.pending.any()):
                break
            if observe is not None:
                observe(step, tracker)
    return tracker.records()


EVAL_OUTCOMES = ("success", "indetermination", "total_success")
"""The outcomes :class:`HeldOutEvaluation` reports, as fractions of its episodes."""
EVAL_SPEED = "success_speed_p90"
"""The field of :class:`HeldOutEvaluation` beside them: the 90th percentile of the §9 successes' largest speed in
the giver palm frame [m/s] (NaN: no success), whose drift towards ``interpenetration_speed`` foretells the
indeterminations (docs/evaluation.md)."""


class HeldOutEvaluation:
    """A policy's mean actions on the same held-out episodes of each env, every time it is called: the evaluation
    of checkpoints while training (``handover.train`` ``eval``), on the episodes ``handover.evaluate`` runs of a
    saved checkpoint with the same env config, seed, episode and world count.

    Args:
        envs: ``{object name: HandoverEnv}``, each of the episodes' seed and world count.
        episodes: Episodes per env, spread over its worlds as :func:`episode_quota` spreads them.
        thresholds: The anomalies' thresholds.
        gamma: Discount of the records' returns (the agent's).
    """

    def __init__(self, envs: dict, episodes: int, thresholds: Thresholds, gamma: float) -> None:
        self.envs, self.episodes, self.thresholds, self.gamma = envs, episodes, thresholds, gamma

    def __call__(self, policy: Callable) -> dict[str, float]:
        """``{"<object>/<outcome>": fraction}`` of ``policy`` (observations -> mean actions) over each env's
        episodes, for the outcomes of :data:`EVAL_OUTCOMES`, and ``"<object>/<EVAL_SPEED>"``."""
        results = {}
        for name, env in self.envs.items():
            records = run_episodes(env, policy, self.episodes, self.thresholds, self.gamma)
            summary = summarize(records, self.thresholds)
            outcomes = summary["outcomes"]
            results.update({f"{name}/{outcome}": outcomes[outcome]["percent"] / 100.0 for outcome in EVAL_OUTCOMES})
            results[f"{name}/{EVAL_SPEED}"] = summary["speed_in_giver_frame_of_successes"].get("p90", math.nan)
        return results
