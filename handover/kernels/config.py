"""Typed reward configuration, mirroring ``conf/reward/*.yaml`` (Hydra group ``reward``).

Pure Python and NumPy: this module imports no Warp, so configs can be built and validated
anywhere. The Warp-side parameter structs are made from it by
:func:`handover.kernels.distances.distance_params_from_config` and
:func:`handover.kernels.reward.reward_params_from_config`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

DISTANCES = ("dq", "euler", "matrix")
"""Allowed values of ``RewardConfig.distance`` (TASK.md §6)."""

COMBINES = ("l2", "sum")
"""Allowed values of ``RewardConfig.combine``: paper eq. 7 (``l2``) or the authors' code (``sum``)."""

EULER_RANGES = ("pi", "two_pi")
"""Allowed values of ``RewardConfig.euler_range``: angles in (-pi, pi] or wrapped to [0, 2 pi) (code)."""

SENSOR_CLASSES = ("proximal", "medial", "fingertip", "thumb", "palm", "other")
"""Link classes of the receiver-hand contact sensors; each class has one weight."""

CONTACT_WEIGHT_SCALE = 1_000_000
"""Contact weights are summed as integers in units of 1e-6 so that the grasp border is exact."""

_MAX_WEIGHT_UNITS = 2**24
"""float32 represents every integer below 2**24 exactly, so unit sums below it convert exactly."""


def _require_choice(name: str, value: Any, allowed: Sequence[str]) -> None:
    if value not in allowed:
        raise ValueError(f"reward.{name}={value!r} is not allowed; allowed values: {', '.join(allowed)}")


def _require_finite(name: str, value: Any, *, minimum: float | None = None, strict: bool = False) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"reward.{name}={value!r} must be a finite number")
    if minimum is not None and (value <= minimum if strict else value < minimum):
        relation = ">" if strict else ">="
        raise ValueError(f"reward.{name}={value!r} must be {relation} {minimum}")


def weight_to_units(name: str, weight: float) -> int:
    """Convert a weight to integer micro-units, refusing weights that are not multiples of 1e-6.

    Args:
        name: field name, used in the error message.
        weight: weight [-], e.g. 0.65.

    Returns:
        ``round(weight * 1e6)``, e.g. 650000.
    """
    units = round(weight * CONTACT_WEIGHT_SCALE)
    # 1e-3 units of slack absorbs the binary representation error of decimal YAML values.
    if abs(weight * CONTACT_WEIGHT_SCALE - units) > 1e-3:
        raise ValueError(f"reward.{name}={weight!r} must be a multiple of 1e-6 (contact sums are exact)")
    return units


@dataclass(kw_only=True)
class ContactWeightsConfig:
    """Weight w_c of one contact sensor by link class (TASK.md §6, code values)."""

    proximal: float = 0.65
    """Proximal phalanx of the index, middle and ring fingers [-]."""
    medial: float = 0.65
    """Medial phalanx of the index, middle and ring fingers [-]."""
    fingertip: float = 0.4
    """Distal phalanx / fingertip of the index, middle and ring fingers [-]."""
    thumb: float = 0.65
    """Every thumb link [-]; thumb sensors form the thumb mask of the grasp rule."""
    palm: float = 0.4
    """Palm [-]."""
    other: float = 0.15
    """Any other hand link, e.g. finger bases [-]."""

    def __post_init__(self) -> None:
        for name in SENSOR_CLASSES:
            value = getattr(self, name)
            _require_finite(f"contact_weights.{name}", value, minimum=0.0)
            weight_to_units(f"contact_weights.{name}", value)


@dataclass(kw_only=True)
class RewardConfig:
    """Every constant of the phased handover reward (TASK.md §6). Mirrors ``conf/reward/*.yaml``."""

    distance: str = "dq"
    """Pose distance: one of :data:`DISTANCES`."""
    combine: str = "l2"
    """How the DQ distance combines its parts: one of :data:`COMBINES` (ignored unless ``distance=dq``)."""
    euler_range: str = "pi"
    """Range of the XYZ Euler angles: one of :data:`EULER_RANGES` (ignored unless ``distance=euler``)."""
    psi: float = 2.1
    """Translation scale of the ``euler`` and ``matrix`` distances [1/m]."""
    mu: float = 0.32
    """Euler-angle scale of the ``euler`` distance [1/rad]."""
    beta: float = 0.32
    """Relative-angle scale of the ``matrix`` distance [1/rad]."""
    k: float = 2.0
    """Decay rate in exp(-k d) [-] (code: 2; paper eq. 2: 1)."""
    alpha: float = 12.0
    """Weight of the manipulation reward alpha exp(-k d_TGT) [-] (paper eq. 6)."""
    grasp_bonus: float = 150.0
    """One-time bonus when the grasp first holds [-] (code)."""
    success_bonus: float = 300.0
    """One-time bonus on success [-] (code)."""
    success_bonus_needs_clean: bool = False
    """Withhold ``success_bonus`` from a success after which the object had slipped through the giver's fingers
    (``task.slip_speed``, the evaluation's interpenetration rule), so that it pays only the handovers the
    evaluation counts as clean (beyond the paper, which pays every success)."""
    slip_penalty: float = 0.0
    """Subtracted once, on the step the object first slips through the giver's fingers (``task.slip_speed``)
    [-] (beyond the paper): the slip's own signal, where withholding the success bonus reaches the slipping
    steps only through GAE's decay over the 45-65 steps to the success."""
    manipulation_needs_hold: bool = False
    """Pay alpha exp(-k d_TGT) only on steps whose contacts meet the grasp condition themselves (beyond
    the paper, whose sticky grasp keeps paying it once the receiver has let go)."""
    not_maneuver_divisor: float = 3.0
    """Divisor of the approach term when m_MAN is false [-] (code: 3)."""
    grasp_threshold: float = 0.4
    """Grasp needs the weighted non-thumb contact sum strictly above this [-]."""
    contact_force_threshold: float = 0.0
    """A sensor is in contact when its force magnitude is strictly above this [N] (code: > 0)."""
    contact_weights: ContactWeightsConfig = field(default_factory=ContactWeightsConfig)
    """Contact weight by link class."""

    def __post_init__(self) -> None:
        if isinstance(self.contact_weights, Mapping):
            # Plain dicts come from YAML; OmegaConf.to_object already passes a dataclass.
            self.contact_weights = _from_mapping(
                ContactWeightsConfig, self.contact_weights, "contact_weights."
            )
        _require_choice("distance", self.distance, DISTANCES)
        _require_choice("combine", self.combine, COMBINES)
        _require_choice("euler_range", self.euler_range, EULER_RANGES)
        for name in ("psi", "mu", "beta", "k", "alpha", "grasp_bonus", "success_bonus", "slip_penalty"):
            _require_finite(name, getattr(self, name), minimum=0.0)
        _require_finite("not_maneuver_divisor", self.not_maneuver_divisor, minimum=0.0, strict=True)
        for name in ("manipulation_needs_hold", "success_bonus_needs_clean"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"reward.{name}={getattr(self, name)!r}: must be true or false")
        _require_finite("grasp_threshold", self.grasp_threshold, minimum=0.0)
        weight_to_units("grasp_threshold", self.grasp_threshold)
        _require_finite("contact_force_threshold", self.contact_force_threshold, minimum=0.0)

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]) -> RewardConfig:
        """Build from a plain mapping (a loaded YAML file or ``OmegaConf.to_container``).

        Raises:
            ValueError: on an unknown key or a bad value; the message names it and the allowed ones.
        """
        return _from_mapping(cls, values, "")

    @property
    def grasp_threshold_units(self) -> int:
        """:attr:`grasp_threshold` in micro-units (see :data:`CONTACT_WEIGHT_SCALE`)."""
        return weight_to_units("grasp_threshold", self.grasp_threshold)


def _from_mapping(cls: type, values: Mapping[str, Any], prefix: str) -> Any:
    allowed = [f.name for f in fields(cls)]
    unknown = sorted(set(values) - set(allowed))
    if unknown:
        raise ValueError(
            f"unknown reward config key(s) {', '.join(prefix + k for k in unknown)}; "
            f"allowed keys: {', '.join(prefix + k for k in allowed)}"
        )
    return cls(**dict(values))


def contact_layout(cfg: RewardConfig, sensor_classes: Sequence[str]) -> tuple[np.ndarray, np.ndarray]:
    """Per-sensor weights (in micro-units) and thumb mask for a sensor layout.

    Args:
        cfg: reward config holding the weight of each link class.
        sensor_classes: link class of each sensor slot, one of :data:`SENSOR_CLASSES`, length S.

    Returns:
        ``(weight_units, thumb_mask)``: int32 array of shape (S,) in units of 1e-6, and a bool
        array of shape (S,) that is true for ``"thumb"`` sensors. Upload both with ``wp.array``.
    """
    for index, name in enumerate(sensor_classes):
        if name not in SENSOR_CLASSES:
            raise ValueError(
                f"sensor {index} has link class {name!r}; allowed classes: {', '.join(SENSOR_CLASSES)}"
            )
    units = np.array(
        [weight_to_units(f"contact_weights.{n}", getattr(cfg.contact_weights, n)) for n in sensor_classes],
        dtype=np.int64,
    )
    if units.sum() >= _MAX_WEIGHT_UNITS:
        raise ValueError(f"sum of contact weights {units.sum() / CONTACT_WEIGHT_SCALE} must stay below 16.7")
    thumb = np.array([n == "thumb" for n in sensor_classes], dtype=bool)
    return units.astype(np.int32), thumb
