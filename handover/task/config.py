"""Typed settings of the handover env, mirroring ``conf/task``, ``conf/perturbation``, ``conf/obs_noise``
and ``conf/curriculum``.

:func:`env_config` turns the composed app config (a plain dict or an OmegaConf node with the groups
``sim``, ``scene``, ``object``, ``reward``, ``perturbation``, ``task`` and optionally ``obs_noise``
and ``curriculum``, both off when absent) into one :class:`EnvConfig`; unknown keys and out-of-range
values fail here, before any simulation is built.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from handover.assets import HAND_JOINTS, object_length
from handover.kernels import RewardConfig
from handover.sim.config import ObjectConfig, SceneConfig, SimConfig, from_dict

PERTURBATIONS = ("none", "moving_giver")
CURRICULA = ("none", "giver_box", "failure_weighted")


def _require_positive(name: str, value: Any, unit: str, infinite: str) -> None:
    """A number > 0 (inf allowed; NaN, strings such as the YAML-only spelling '.inf' on the command line, refused)."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not value > 0:
        raise ValueError(f"task.{name} must be a number > 0 [{unit}] (inf: {infinite}), got {value!r} "
                         f"(on the command line: inf, not .inf)")


@dataclass(kw_only=True)
class TaskConfig:
    """Actions, observations, frames, episode end and resets (TASK.md §2-§5, §9); see docs/task.md."""

    episode_length: int = 275
    """Policy steps per episode."""
    action_gain: float = 1.0
    """Actions are multiplied by this, then clipped to [-1, 1]."""
    tool_translation_step: float = 0.02
    """Tool translation per unit action [m], tool frame."""
    tool_rotation_step_deg: float = 8.5
    """Tool rotation per unit action [deg], Euler XYZ in the tool frame."""
    ik_damping: float = 0.01
    """Lambda of the damped-least-squares IK step."""
    synergy_step: float = 0.075
    """Hand joint increment per unit synergy action [rad], times each joint's gain."""
    synergies: tuple[dict[str, float], ...] = ()
    """Three synergies: per-joint gains by hand joint name; also the observation groups."""
    hand_fixed_q: dict[str, float] = field(default_factory=dict)
    """Hand joints held at these angles [rad] whatever the action."""
    synergy_obs_rounding: float = 0.1
    """Joint angles are rounded to this [rad] before the synergy means; 0 disables."""
    critic_obs: bool = False
    """Also return the privileged ``critic`` observation group."""
    touch_obs: bool = False
    """Also return the ``touch`` observation group: the receiver hand's 16 joint angles [rad] and its contact
    sensors (1 touching), what it feels of its own grip (beyond the paper)."""
    giver_obs: bool = False
    """Also return the ``giver`` observation group: the giver's palm pose and whether it touches the object."""
    object_obs: bool = False
    """Also return the ``object`` observation group: which object is handed over, as its shape (1 cylinder,
    0 box), length and width [m], the same on every step (beyond the paper)."""
    grasp_frame_quat: tuple[float, float, float, float] = (0.70710678, 0.0, 0.0, 0.70710678)
    """Grasp frame orientation in the object frame (x, y, z, w)."""
    grasp_end_inset: float | None = None
    """[m] if set, the grasp frame sits this far inside every object's lower end face, replacing
    ``object.grasp_offset`` (beyond the paper). 0.05 keeps TASK.md's 0.175 m from the centre on the 0.45 m
    objects and gives 0.125 m on the 0.35 m ones, where the 0.175 m is the end face itself."""
    hand_frame_offset: tuple[float, float, float] = (0.031, 0.0, -0.0356)
    """Back frame to hand frame [m], in the tool frame."""
    symmetric_grasp: bool = False
    """The grasp frame turned about the object's long axis by the one of ``object.axial_symmetry``'s turns that
    brings it nearest the hand frame's orientation, every step (beyond the paper, whose frame is fixed on the
    object): the receiver may take a round object from any side, a square one from any face. It is the frame
    observed, the hand and target distances' and the §9 success's."""
    drop_height: float = 0.25
    tool_min_height: float = 0.1
    tool_max_speed: float = 10.0
    object_max_distance: float = 1.0
    """[m] the grasp frame farther than this from the target ends the episode: object lost (beyond §9)."""
    success_distance: float = 0.05
    giver_release_force: float = 0.0
    slip_speed: float = 0.5
    """[m/s] an object faster than this in the giver palm frame while the giver touches it (force above
    ``giver_release_force``) has slipped through the giver's fingers: the evaluation's interpenetration rule
    (``thresholds.interpenetration_speed``) measured while training, for ``/episode/slipped_success`` and
    ``reward.success_bonus_needs_clean``."""
    slip_window: float = 0.1
    """[s] that speed is the displacement over this window (whole control steps), as ``thresholds.speed_window``."""
    giver_release_speed: float = 2.0
    """[rad/s] the giver hand opens with its targets moving at most this fast (inf: at once, the code)."""
    success_counts_as_timeout: bool = False
    giver_position_range: tuple[float, float, float] = (0.15, 0.15, 0.15)
    """Half-widths of the giver palm position box [m], world axes."""
    giver_rotation_range: tuple[float, float, float] = (0.3, 0.6, 0.3)
    """Half-widths of the roll, pitch, yaw box [rad] (extrinsic XYZ about world axes)."""
    bank_size: int = 4096
    bank_ik_seeds: int = 2
    bank_ik_noise: float = 0.3
    bank_ik_iterations: int = 30
    bank_position_tolerance: float = 0.001
    bank_rotation_tolerance: float = 0.01
    log_interval: int | None = None
    """Steps between host reads of the episode statistics; None: resolved by :func:`env_config`."""

    def __post_init__(self) -> None:
        if len(self.synergies) != 3:
            raise ValueError(f"task.synergies needs 3 synergies, got {len(self.synergies)}")
        for name in [n for s in self.synergies for n in s] + list(self.hand_fixed_q):
            if name not in HAND_JOINTS:
                raise ValueError(f"task: unknown hand joint {name!r}; allowed: {', '.join(HAND_JOINTS)}")
        moved = {n for s in self.synergies for n in s}
        if moved & set(self.hand_fixed_q):
            raise ValueError(f"task: joints {sorted(moved & set(self.hand_fixed_q))} are both fixed and moved")
        for name in ("episode_length", "bank_size", "bank_ik_seeds", "bank_ik_iterations"):
            if not isinstance(getattr(self, name), int) or getattr(self, name) < 1:
                raise ValueError(f"task.{name} must be a positive integer, got {getattr(self, name)!r}")
        if self.log_interval is not None and (not isinstance(self.log_interval, int) or self.log_interval < 1):
            raise ValueError(f"task.log_interval must be null or a positive integer, got {self.log_interval!r}")
        _require_positive("giver_release_speed", self.giver_release_speed, "rad/s", "at once")
        _require_positive("object_max_distance", self.object_max_distance, "m", "never lost")
        _require_positive("slip_speed", self.slip_speed, "m/s", "never slipped")
        if isinstance(self.slip_window, bool) or not isinstance(self.slip_window, int | float) or not (
                0 < self.slip_window < math.inf):  # fmt: skip
            raise ValueError(f"task.slip_window must be a finite number > 0 [s], got {self.slip_window!r}")
        if not math.isclose(math.hypot(*self.grasp_frame_quat), 1.0, abs_tol=1e-4):
            raise ValueError(f"task.grasp_frame_quat must be a unit quaternion, got {self.grasp_frame_quat}")

    @property
    def tool_rotation_step(self) -> float:
        """Tool rotation per unit action [rad]."""
        return math.radians(self.tool_rotation_step_deg)


@dataclass(kw_only=True)
class PerturbationConfig:
    """TASK.md §8: ``none`` or ``moving_giver`` (giver palm drifts inside the reset box)."""

    name: str = "none"
    linear_speed: float = 0.0
    """Giver palm speed [m/s]."""
    angular_speed: float = 0.0
    """Giver palm angular speed [rad/s]."""
    ik_damping: float = 0.05
    """Lambda of the giver's per-step DLS IK (larger than the receiver's: the box reaches the edge
    of the UR5e's workspace, where a small lambda lets the arm jump)."""

    def __post_init__(self) -> None:
        if self.name not in PERTURBATIONS:
            raise ValueError(f"perturbation.name={self.name!r}; allowed: {', '.join(PERTURBATIONS)}")


@dataclass(kw_only=True)
class ObservationNoiseConfig:
    """Gaussian noise on the ``policy`` observations (the ``critic`` group stays exact); all 0: none."""

    name: str = "none"
    tool_position: float = 0.0
    """[m] std per axis of the tool position."""
    tool_rotation: float = 0.0
    """[rad] std per component of the rotation vector of a small rotation of the tool orientation."""
    object_position: float = 0.0
    """[m] std per axis of the grasp frame position."""
    object_rotation: float = 0.0
    """[rad] likewise for the grasp frame orientation."""
    synergy: float = 0.0
    """[rad] std of each synergy mean."""

    def __post_init__(self) -> None:
        for key in ("tool_position", "tool_rotation", "object_position", "object_rotation", "synergy"):
            value = getattr(self, key)
            if not isinstance(value, int | float) or not math.isfinite(value) or value < 0:
                raise ValueError(f"obs_noise.{key} must be a finite std >= 0, got {value!r}")


@dataclass(kw_only=True)
class CurriculumConfig:
    """``giver_box``: resets draw the giver pose from the bank entries nearest the box centre first.

    The bank is ordered by each entry's distance from the centre (RMS of its six offsets over their
    half-widths); resets draw from the first ``level`` fraction of it. Each time ``min_episodes`` more
    episodes have ended (over as many log reads, one per PPO iteration, as that takes), the level grows
    by ``step`` if their success rate is ``success_threshold`` or more, up to 1 (the whole box).
    ``none``: the whole box from the start.

    ``failure_weighted`` (the whole box from the start; the ``giver_box`` keys unused): resets draw each bank
    entry in proportion to ``floor`` plus its failure rate, ``(failures + prior_failure * prior_episodes) /
    (episodes + prior_episodes)`` over the episodes that started from it, each log read (one PPO iteration)
    redrawing the weights and then keeping ``decay`` of every count: the starts the policy fails from come more
    often, and every start keeps at least ``floor / (floor + 1)`` of its failing peers' share.
    """

    name: str = "none"
    start_level: float = 1.0
    step: float = 0.0
    success_threshold: float = 1.0
    min_episodes: int = 1
    floor: float = 0.1
    prior_episodes: float = 1.0
    prior_failure: float = 0.5
    decay: float = 0.98

    def __post_init__(self) -> None:
        if self.name not in CURRICULA:
            raise ValueError(f"curriculum.name={self.name!r}; allowed: {', '.join(CURRICULA)}")
        if not 0.0 < self.start_level <= 1.0:
            raise ValueError(f"curriculum.start_level must be in (0, 1], got {self.start_level!r}")
        if not 0.0 <= self.step <= 1.0:
            raise ValueError(f"curriculum.step must be in [0, 1], got {self.step!r}")
        if not 0.0 <= self.success_threshold <= 1.0:
            raise ValueError(f"curriculum.success_threshold must be in [0, 1], got {self.success_threshold!r}")
        if not isinstance(self.min_episodes, int) or self.min_episodes < 1:
            raise ValueError(f"curriculum.min_episodes must be a positive integer, got {self.min_episodes!r}")
        if not self.floor > 0.0:
            raise ValueError(f"curriculum.floor must be > 0 (every start stays drawn), got {self.floor!r}")
        if not self.prior_episodes > 0.0:
            raise ValueError(f"curriculum.prior_episodes must be > 0, got {self.prior_episodes!r}")
        if not 0.0 <= self.prior_failure <= 1.0:
            raise ValueError(f"curriculum.prior_failure must be in [0, 1], got {self.prior_failure!r}")
        if not 0.0 < self.decay <= 1.0:
            raise ValueError(f"curriculum.decay must be in (0, 1], got {self.decay!r}")


@dataclass(kw_only=True)
class EnvConfig:
    """Everything :class:`handover.task.HandoverEnv` is built from."""

    sim: SimConfig
    scene: SceneConfig
    object: ObjectConfig
    reward: RewardConfig
    task: TaskConfig
    perturbation: PerturbationConfig
    obs_noise: ObservationNoiseConfig = field(default_factory=ObservationNoiseConfig)
    curriculum: CurriculumConfig = field(default_factory=CurriculumConfig)
    seed: int = 0
    """Seeds the reset bank and the per-world reset draws."""


def _plain(cfg: Any) -> dict:
    """A plain nested dict from a dict or an OmegaConf node (interpolations resolved)."""
    if isinstance(cfg, dict):
        return cfg
    from omegaconf import OmegaConf

    return OmegaConf.to_container(cfg, resolve=True)  # type: ignore[return-value]


def _grasp_offset_from_end(object_name: str, inset: Any) -> float:
    """The grasp frame's offset from the centre [m] (negative: towards the lower end) ``inset`` inside the lower
    end face of ``object_name``."""
    half = 0.5 * object_length(object_name)
    if isinstance(inset, bool) or not isinstance(inset, int | float) or not 0.0 <= inset <= half:
        raise ValueError(f"task.grasp_end_inset must be null or a number in [0, {half}] [m] (half the length of "
                         f"{object_name}), got {inset!r}")
    return -(half - inset)


def env_config(cfg: Any) -> EnvConfig:
    """Build an :class:`EnvConfig` from the composed app config (groups as in ``conf/``).

    ``seed`` comes from the top-level ``seed`` key (default 0). A null ``task.log_interval`` becomes
    ``agent.num_steps_per_env`` when the config has an agent, else 1.
    """
    values = _plain(cfg)
    missing = [g for g in ("sim", "scene", "object", "reward", "perturbation", "task") if g not in values]
    if missing:
        raise ValueError(f"env config lacks the groups {missing}")
    task_values = dict(values["task"])
    if "synergies" in task_values:
        task_values["synergies"] = tuple(dict(s) for s in task_values["synergies"])
    task = from_dict(TaskConfig, task_values)
    if task.log_interval is None:
        agent = values.get("agent") or {}
        task.log_interval = int(agent.get("num_steps_per_env", 1))
    obj = from_dict(ObjectConfig, values["object"])
    if task.grasp_end_inset is not None:
        obj.grasp_offset = _grasp_offset_from_end(obj.name, task.grasp_end_inset)
    return EnvConfig(
        sim=from_dict(SimConfig, values["sim"]),
        scene=from_dict(SceneConfig, values["scene"]),
        object=obj,
        reward=RewardConfig.from_dict(values["reward"]),
        task=task,
        perturbation=from_dict(PerturbationConfig, values["perturbation"]),
        obs_noise=from_dict(ObservationNoiseConfig, values.get("obs_noise") or {}),
        curriculum=from_dict(CurriculumConfig, values.get("curriculum") or {}),
        seed=int(values.get("seed", 0) or 0),
    )
