"""Typed settings of the simulation layer, mirrored by ``conf/sim/*.yaml`` and ``conf/object/*.yaml``.

Hydra composes the YAML; :func:`from_dict` turns one node into these dataclasses and rejects unknown
keys, so a typo in an override fails before any simulation starts.
"""

from __future__ import annotations

import dataclasses
import typing
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

from omegaconf import DictConfig, OmegaConf

T = TypeVar("T")

CONF_DIR = Path(__file__).resolve().parents[2] / "conf"
"""The Hydra config tree (``conf/``) of the repository (the package is installed editable)."""


@dataclass(kw_only=True)
class SolverConfig:
    """MuJoCo-Warp solver options (see ``newton.solvers.SolverMuJoCo``)."""

    solver: str = "newton"
    integrator: str = "implicitfast"
    cone: str = "elliptic"
    impratio: float = 10.0
    iterations: int = 20
    ls_iterations: int = 10
    njmax: int = 450
    """Constraint rows per world; must fit the busiest world or constraints are dropped."""
    nconmax: int = 120
    """Contact points per world; an overflow is counted per world in ``HandoverScene.overflow_count``."""
    multiccd: bool = False
    """MuJoCo's multi-point convex collision: up to 4 contact points per geom pair of faces or edges
    (cylinder-box, cylinder-capsule, box-mesh, ...) instead of 1. Box-box pairs get several either way,
    so without it a cylinder rests on each finger link at one point, a box on a face."""
    print_iteration_limits: bool = False
    """Let MuJoCo-Warp print its "iterations limit reached" notices, one line per world and physics step that
    stops at ``iterations`` or ``ls_iterations`` (about 6,000 a minute in a grasping training run). The
    steps are counted either way, in ``HandoverScene.iteration_limit_count``."""


@dataclass(kw_only=True)
class DriveConfig:
    """Joint-space PD drive of one group of joints (MuJoCo-Warp units: N·m/rad, N·m·s/rad, N·m)."""

    stiffness: float
    damping: float
    effort: float
    armature: float | None = None
    """Overrides the asset's armature [kg·m²] when set."""


def _drive(stiffness: float, damping: float, effort: float) -> DriveConfig:
    return DriveConfig(stiffness=stiffness, damping=damping, effort=effort)


@dataclass(kw_only=True)
class SimConfig:
    """Device, world count, timing and solver of the vectorised scene."""

    device: str = "cpu"
    """Warp device: ``cpu``, ``cuda`` or ``cuda:N``."""
    num_envs: int = 4
    """Number of worlds."""
    dt: float = 1.0 / 275.0
    """Physics step [s] (TASK.md §2)."""
    substeps: int = 3
    """Physics steps per control step."""
    use_graph: bool = True
    """Capture one control step as a CUDA graph (also replayable on CPU)."""
    solver: SolverConfig = field(default_factory=SolverConfig)
    receiver_arm_drive: DriveConfig = field(default_factory=lambda: _drive(800.0, 10.0, 87.0))
    """The receiver arm. Its targets are measured angles plus increments, so it moves at about
    stiffness/damping times the increment per second: damping sets its top speed."""
    receiver_hand_drive: DriveConfig = field(default_factory=lambda: _drive(3.0, 0.03, 0.5))
    """The receiver hand (the policy's synergy increments; damping sets the closing speed)."""
    giver_arm_drive: DriveConfig = field(default_factory=lambda: _drive(800.0, 40.0, 87.0))
    """The giver arm, which holds its pose or tracks the slow moving-giver target."""
    giver_hand_drive: DriveConfig = field(default_factory=lambda: _drive(3.0, 2.0, 0.5))
    """The giver hand, which holds still and then opens to a fixed pose: more damping opens it gently."""
    giver_friction: float = 1.0
    """Coulomb friction of every giver shape (the converted menagerie geoms have 1.0). A contact takes the larger
    of its two shapes' (MuJoCo's rule), so it only lowers the giver's grip on an object of lower friction."""
    receiver_friction: float = 1.0
    """Coulomb friction of every receiver shape, as ``giver_friction``."""

    def __post_init__(self) -> None:
        for name in ("giver_friction", "receiver_friction"):
            value = getattr(self, name)
            if not value >= 0:
                raise ValueError(f"sim.{name} must be a friction coefficient >= 0, got {value!r}")

    @property
    def control_dt(self) -> float:
        """Policy step [s]."""
        return self.dt * self.substeps


@dataclass(kw_only=True)
class ObjectConfig:
    """The handed-over object (TASK.md §7) and how the giver holds it; the long axis is local z."""

    name: str
    """One of ``handover.assets.OBJECTS`` (whose USD layer gives shape and size)."""
    mass: float = 0.00025
    """[kg]: the paper's code used 0.25 g; ``object.mass=0.1`` gives a realistic object, under whose weight the
    receiver hand's drives give way when it is held by its end (docs/task.md, "Limits found")."""
    friction: float = 1.0
    grasp_offset: float = -0.175
    """Grasp frame origin on the long axis from the centre [m] (TASK.md §4: 0.175 m)."""
    axial_symmetry: int = 1
    """Turns about the long axis that map the object onto itself, as their count in one revolution: 1 none, 4 a
    square prism, 0 every turn (a cylinder). ``task.symmetric_grasp`` lets the grasp frame take any of them."""
    giver_hand_target: dict[str, float] = field(default_factory=dict)
    """Giver hand joint targets [rad] that close the hand on this object, by joint name (others 0)."""
    giver_hand_q: dict[str, float] = field(default_factory=dict)
    """Giver hand joint angles [rad] where the hand settles under those targets (the reset pose)."""
    pos_in_giver_palm: tuple[float, float, float] = (0.031, 0.06, -0.02)
    """Object centre in the giver palm frame [m] in that grasp."""
    quat_in_giver_palm: tuple[float, float, float, float] = (0.0, 0.70710678, -0.70710678, 0.0)
    """Object orientation in the giver palm frame (x, y, z, w) in that grasp."""

    def __post_init__(self) -> None:
        from handover.assets.objects import check_object

        check_object(self.name)
        if self.mass <= 0:
            raise ValueError(f"object.mass must be positive, got {self.mass}")
        if not isinstance(self.axial_symmetry, int) or self.axial_symmetry < 0:
            raise ValueError(f"object.axial_symmetry must be an integer >= 0 (1 none, 4 a square prism, 0 a "
                             f"cylinder), got {self.axial_symmetry!r}")  # fmt: skip


@dataclass(kw_only=True)
class SceneConfig:
    """Where the robots stand and how the giver holds the object (TASK.md §1, §3)."""

    giver_base_pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    receiver_base_pos: tuple[float, float, float] = (-0.95, 0.15, 0.25)
    giver_home_q: tuple[float, ...] = ()
    """Giver arm joints [rad] at the nominal handover pose."""
    receiver_start_q: tuple[float, ...] = ()
    """Receiver arm joints [rad] at the start of every episode."""
    receiver_hand_open_q: dict[str, float] = field(default_factory=dict)
    """Receiver hand joint angles [rad] at the start (others 0)."""


def compose_config(overrides: Sequence[str] = (), config_name: str = "train") -> DictConfig:
    """``conf/<config_name>.yaml`` composed by Hydra with ``overrides`` (e.g. ``["sim=cpu", "object=cylinder"]``).

    For tools and tests outside a Hydra app: the presets share fragments through Hydra defaults lists
    (``conf/shared/``), so a group file read on its own is not the whole preset.
    """
    from hydra import compose, initialize_config_dir

    with initialize_config_dir(str(CONF_DIR), version_base="1.3"):
        return compose(config_name, overrides=list(overrides))


def refuse_foreign_keys(cfg: DictConfig, config_name: str) -> None:
    """Refuse a composed ``conf/<config_name>.yaml`` with a top-level key that neither it nor its defaults list
    gives, naming them: composition lets a global preset add keys, so an ``experiment`` written for another
    entry point (``four_objects``, for ``handover.train``, in ``handover.imitate``) would pass unread. Not for
    ``handover.train``, whose ``env_factory`` may read keys of its own (``+fake_env.obs_dim=20``)."""
    foreign = sorted(set(cfg) - _own_keys(config_name))
    if foreign:
        raise ValueError(f"{', '.join(foreign)}: not keys of conf/{config_name}.yaml; an experiment preset written "
                         f"for another entry point? (conf/experiment/, each file's first lines name its entry point)")


def _own_keys(config_name: str) -> set[str]:
    """Top-level keys of ``conf/<config_name>.yaml`` composed: its own, one per group of its defaults list (the
    group's name or its ``@package``), and those of a primary config it extends (``tables`` extends ``evaluate``)."""
    primary = OmegaConf.load(CONF_DIR / f"{config_name}.yaml")
    keys = {key for key in primary if key != "defaults"}
    for entry in primary.get("defaults", []):
        name = entry if isinstance(entry, str) else next(iter(entry))
        path, _, package = name.partition("@")
        if path == "_self_":
            continue
        if isinstance(entry, str) and not package:  # another primary config, merged at the root
            keys |= _own_keys(path)
        else:
            keys.add((package or path).split(".")[0])
    return keys


def group_choices(group: str) -> list[str]:
    """The preset names of config group ``group`` (``conf/<group>/*.yaml``)."""
    return sorted(path.stem for path in (CONF_DIR / group).glob("*.yaml"))


def group_preset(group: str, name: str) -> DictConfig:
    """The ``conf/<group>/<name>.yaml`` preset of a flat group (``object``, ``perturbation``); a name not
    there is refused with the allowed ones."""
    if name not in group_choices(group):
        raise ValueError(f"{group} {name!r} is not one of {', '.join(group_choices(group))}")
    return OmegaConf.load(CONF_DIR / group / f"{name}.yaml")


def node_to(cls: type[T], node: DictConfig, **overrides: Any) -> T:
    """One composed config node (``cfg.sim``, ``cfg.scene``, ...) as its dataclass, with ``overrides``."""
    return from_dict(cls, {**OmegaConf.to_container(node, resolve=True), **overrides})


def from_dict(cls: type[T], values: dict[str, Any] | None) -> T:
    """Build a (nested) config dataclass from a plain dict, rejecting unknown keys by name."""
    values = dict(values or {})
    fields = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(values) - fields)
    if unknown:
        raise ValueError(f"unknown {cls.__name__} keys {unknown}; allowed: {sorted(fields)}")
    hints = typing.get_type_hints(cls)
    kwargs = {}
    for name, value in values.items():
        if dataclasses.is_dataclass(hints[name]) and isinstance(value, dict):
            value = from_dict(hints[name], value)
        elif isinstance(value, list):
            value = tuple(value)
        kwargs[name] = value
    return cls(**kwargs)
