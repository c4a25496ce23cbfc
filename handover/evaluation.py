"""Evaluation outcomes (TASK.md §10): per-episode measurements, the classifier and the statistics.

:class:`EpisodeTracker` measures, per world and over its first episode only, what the anomaly rules
need; :func:`classify_episode` turns one :class:`EpisodeRecord` into ``success``, ``indetermination``
or ``fail`` from :class:`Thresholds` alone (a pure function, tested on constructed episodes).

Anomalies, all measured on control steps at which the giver still touches the object (giver-object
contact force > ``contact_force``, the last physics substep's contacts):

- **interpenetration**: the object's speed *in the giver palm frame* (finite difference of the object
  centre expressed in the palm frame, over one control step). A held object moves with the palm; an
  object that is pulled through the giver's fingers moves fast relative to them while still touching.
- **snatch**: the object's world speed (finite difference of its centre) while the giver touches it.
- **overflow**: any physics step of the episode whose contact or constraint buffers overflowed
  (``HandoverScene.overflow_count``).

The ending step itself is not measured (the env has already reset that world's bodies); a success
step has no giver contact by definition, so no success anomaly is missed by that.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import torch

from handover.kernels import episode as ek

OUTCOMES = ("success", "indetermination", "fail")


@dataclass(frozen=True, kw_only=True)
class Thresholds:
    """Anomaly thresholds (``conf/evaluate.yaml`` ``thresholds``), reported with every result."""

    interpenetration_speed: float = 0.5
    """[m/s] object speed in the giver palm frame, while touching the giver, above which it went through."""
    snatch_speed: float = 1.0
    """[m/s] object world speed, while touching the giver, above which it was snatched unphysically."""
    contact_force: float = 0.0
    """[N] giver-object force above which the giver counts as touching (§9 release: 0)."""


@dataclass(frozen=True, kw_only=True)
class EpisodeRecord:
    """Measurements of one episode (a world's first)."""

    world: int
    outcome_bits: int
    """``handover.kernels.episode.OUTCOME_*`` bits of the ending step (0: did not end)."""
    length: int
    max_speed_in_giver_frame: float = 0.0
    """[m/s] while touching the giver."""
    max_speed_touching_giver: float = 0.0
    """[m/s] world speed while touching the giver."""
    overflow_steps: int = 0
    """Physics steps with overflowed contact/constraint buffers."""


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
    """The §9 ending of a non-success episode, for the report."""
    bits = record.outcome_bits
    for name, bit in (("drop", ek.OUTCOME_DROP), ("tool_low", ek.OUTCOME_TOOL_LOW),
                      ("tool_fast", ek.OUTCOME_TOOL_FAST), ("receiver_ground", ek.OUTCOME_RECEIVER_GROUND),
                      ("nonfinite", ek.OUTCOME_NONFINITE), ("timeout", ek.OUTCOME_TIMEOUT)):  # fmt: skip
        if bits & bit:
            return name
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
    """Counts, percentages and Wilson intervals of the outcomes (and of total success), plus the thresholds."""
    labels = [classify_episode(r, thresholds) for r in records]
    n = len(records)
    counts = {name: labels.count(name) for name in OUTCOMES}
    counts["total_success"] = counts["success"] + counts["indetermination"]
    outcomes = {}
    for name, count in counts.items():
        low, high = wilson_interval(count, n)
        outcomes[name] = {"count": count, "percent": 100.0 * count / n if n else 0.0,
                          "ci95_percent": [100.0 * low, 100.0 * high]}  # fmt: skip
    reasons: dict[str, int] = {}
    for record, label in zip(records, labels, strict=True):
        key = fail_reason(record) if label == "fail" else label
        reasons[key] = reasons.get(key, 0) + 1
    anomaly_counts = {a: sum(a in anomalies(r, thresholds) for r in records if r.outcome_bits & ek.OUTCOME_SUCCESS)
                      for a in ("interpenetration", "snatch", "overflow")}  # fmt: skip
    return {"episodes": n, "outcomes": outcomes, "endings": reasons, "anomalies_of_successes": anomaly_counts,
            "thresholds": asdict(thresholds)}  # fmt: skip


def markdown_table(summary: dict, title: str) -> str:
    """The summary as a Markdown table (outcome, count, %, 95 % CI) with the thresholds below it."""
    lines = [f"# {title}", "", f"{summary['episodes']} episodes.", "",
             "| outcome | count | % | 95 % CI (Wilson) |", "|---|---|---|---|"]  # fmt: skip
    for name, row in summary["outcomes"].items():
        low, high = row["ci95_percent"]
        lines.append(f"| {name} | {row['count']} | {row['percent']:.1f} | {low:.1f}-{high:.1f} |")
    lines += ["", "Endings: " + _joined(dict(sorted(summary["endings"].items()))),
              "Anomalies among §9 successes: " + _joined(summary["anomalies_of_successes"]),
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
    """Per-world measurements of each world's first episode, fed once per control step.

    Args:
        num_envs: Worlds.
        control_dt: [s] one control step.
        thresholds: Only ``contact_force`` is used here (what counts as touching).
        device: Torch device of the env's tensors.
    """

    def __init__(self, num_envs: int, control_dt: float, thresholds: Thresholds, device) -> None:
        self.dt, self.contact_force = control_dt, thresholds.contact_force
        zeros = torch.zeros(num_envs, device=device)
        self.pending = torch.ones(num_envs, dtype=torch.bool, device=device)
        self.outcome = torch.zeros(num_envs, dtype=torch.int64, device=device)
        self.length = torch.zeros(num_envs, dtype=torch.int64, device=device)
        self.max_in_giver, self.max_touching = zeros.clone(), zeros.clone()
        self.overflow = torch.zeros(num_envs, dtype=torch.int64, device=device)
        self._previous: tuple[torch.Tensor, torch.Tensor] | None = None

    def start(self, object_p: torch.Tensor, palm: torch.Tensor) -> None:
        """The state after the reset: object centre (N, 3), giver palm (N, 7) (p, q xyzw), world frame."""
        self._previous = (object_p.clone(), _rotate_inverse(palm[:, 3:], object_p - palm[:, :3]))

    def update(self, step: int, dones: torch.Tensor, outcome: torch.Tensor, object_p: torch.Tensor, palm: torch.Tensor,
               giver_force: torch.Tensor, overflow_count: torch.Tensor) -> torch.Tensor:  # fmt: skip
        """Add one control step (values after ``env.step``); returns the mask of the worlds measured on it."""
        ended = self.pending & (dones > 0)
        self.outcome[ended] = outcome[ended].long()
        self.length[ended] = step + 1
        live = self.pending & ~ended  # the ended worlds' bodies are already reset
        in_palm = _rotate_inverse(palm[:, 3:], object_p - palm[:, :3])
        prev_p, prev_in_palm = self._previous
        speed = (object_p - prev_p).norm(dim=1) / self.dt
        speed_in_giver = (in_palm - prev_in_palm).norm(dim=1) / self.dt
        touching = live & (giver_force > self.contact_force)
        self.max_touching = torch.where(touching, self.max_touching.maximum(speed), self.max_touching)
        self.max_in_giver = torch.where(touching, self.max_in_giver.maximum(speed_in_giver), self.max_in_giver)
        # overflow_count is cumulative since the world's reset (and zeroed by it)
        self.overflow = torch.where(live, self.overflow.maximum(overflow_count.long()), self.overflow)
        self.pending &= ~ended
        self._previous = (object_p.clone(), in_palm)
        return live

    def records(self) -> list[EpisodeRecord]:
        """One record per world; a world still pending has outcome 0 (did not end: a fail)."""
        cols = [t.cpu().tolist() for t in (self.outcome, self.length, self.max_in_giver, self.max_touching,
                                           self.overflow)]  # fmt: skip
        return [EpisodeRecord(world=w, outcome_bits=o, length=n, max_speed_in_giver_frame=a,
                              max_speed_touching_giver=b, overflow_steps=c)
                for w, (o, n, a, b, c) in enumerate(zip(*cols, strict=True))]  # fmt: skip
