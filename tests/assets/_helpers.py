"""Helpers of the asset tests: Newton imports of a robot with labels mapped to MuJoCo names."""

from __future__ import annotations

import re
from dataclasses import dataclass

import mujoco
import newton
import warp as wp
from newton.solvers import SolverMuJoCo

from handover.assets import schema_resolvers

wp.config.quiet = True


def new_builder() -> newton.ModelBuilder:
    builder = newton.ModelBuilder()
    SolverMuJoCo.register_custom_attributes(builder)
    return builder


def load_usd(path) -> newton.ModelBuilder:
    """A builder holding one USD layer, imported the way the scene imports it."""
    builder = new_builder()
    builder.add_usd(str(path), schema_resolvers=schema_resolvers())
    return builder


@dataclass
class Imported:
    """One robot imported into Newton, with labels mapped back to MuJoCo names."""

    builder: newton.ModelBuilder
    model: newton.Model
    body: dict[str, int]
    """MuJoCo body name -> body index."""
    joint: dict[str, int]
    """MuJoCo joint name (``<body>_joint`` for welds) -> joint index."""


def _mj_name(label: str, names: set[str], usd_root: str | None) -> str:
    if usd_root is not None:  # USD labels are prim paths /<robot>/<MuJoCo name>
        return label.removeprefix(f"/{usd_root}/")
    # MJCF labels nest the whole body path; the longest known suffix is the name.
    return max((n for n in names if label == n or label.endswith("/" + n)), key=len)


def imported(builder: newton.ModelBuilder, mj: mujoco.MjModel, usd_root: str | None) -> Imported:
    bodies = {mj.body(b).name for b in range(1, mj.nbody)}
    joints = {mj.joint(j).name for j in range(mj.njnt)} | {b + "_joint" for b in bodies}
    return Imported(
        builder=builder,
        model=builder.finalize(),
        body={_mj_name(lab, bodies, usd_root): i for i, lab in enumerate(builder.body_label)},
        joint={_mj_name(lab, joints, usd_root): i for i, lab in enumerate(builder.joint_label)},
    )


GEOM_INDEX = re.compile(r"geom_(\d+)$")


@dataclass
class RobotPair:
    name: str
    mj: mujoco.MjModel
    usd: Imported
    mjcf: Imported
