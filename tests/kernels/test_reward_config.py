"""RewardConfig: the YAML presets, validation errors, and conversion to the Warp parameter structs."""

from dataclasses import asdict, fields

import pytest
from omegaconf import OmegaConf

from handover.kernels import (
    ContactWeightsConfig,
    RewardConfig,
    contact_layout,
    distance_params_from_config,
    reward_params_from_config,
)
from handover.sim.config import compose_config


@pytest.mark.parametrize("name", ["dq", "euler", "matrix"])
def test_yaml_presets_compose_and_mirror_the_dataclass(name):
    """Each composed preset names its distance and lists exactly the dataclass fields, with the §6 values."""
    raw = OmegaConf.to_container(compose_config([f"reward={name}"]).reward, resolve=True)
    assert set(raw) == {f.name for f in fields(RewardConfig)}
    assert set(raw["contact_weights"]) == {f.name for f in fields(ContactWeightsConfig)}
    cfg = RewardConfig.from_dict(raw)
    assert cfg.distance == name
    assert asdict(cfg) == {**asdict(RewardConfig()), "distance": name}


def test_defaults_are_the_task_values():
    """Defaults are TASK.md §6: psi 2.1, mu 0.32, beta 0.32, k 2, alpha 12, bonuses 150 / 300."""
    cfg = RewardConfig()
    assert (cfg.psi, cfg.mu, cfg.beta, cfg.k, cfg.alpha) == (2.1, 0.32, 0.32, 2.0, 12.0)
    assert (cfg.grasp_bonus, cfg.success_bonus, cfg.not_maneuver_divisor) == (150.0, 300.0, 3.0)
    assert cfg.grasp_threshold_units == 400000
    w = cfg.contact_weights
    assert (w.proximal, w.medial, w.fingertip, w.thumb, w.palm, w.other) == (0.65, 0.65, 0.4, 0.65, 0.4, 0.15)


@pytest.mark.parametrize(
    ("overrides", "fragments"),
    [
        ({"distance": "quaternion"}, ["'quaternion'", "dq, euler, matrix"]),
        ({"combine": "max"}, ["'max'", "l2, sum"]),
        ({"euler_range": "deg"}, ["'deg'", "pi, two_pi"]),
        ({"k": -1.0}, ["reward.k=-1.0", ">= 0"]),
        ({"slip_penalty": -500.0}, ["reward.slip_penalty=-500.0", ">= 0"]),
        ({"not_maneuver_divisor": 0.0}, ["not_maneuver_divisor=0.0", "> 0"]),
        ({"alpha": float("nan")}, ["alpha=nan", "finite"]),
        ({"manipulation_needs_hold": "yes"}, ["manipulation_needs_hold='yes'", "true or false"]),
        ({"success_bonus_needs_clean": 1}, ["success_bonus_needs_clean=1", "true or false"]),
        ({"psi": "2.1"}, ["psi='2.1'", "finite number"]),
        ({"grasp_threshold": 0.4000001}, ["grasp_threshold=0.4000001", "multiple of 1e-6"]),
        ({"contact_weights": {"palm": -0.4}}, ["contact_weights.palm=-0.4"]),
        ({"contact_weights": {"knuckle": 0.1}}, ["contact_weights.knuckle", "contact_weights.palm"]),
        ({"gamma": 0.99}, ["gamma", "allowed keys", "distance"]),
    ],
)
def test_bad_values_raise_naming_the_value_and_the_allowed_ones(overrides, fragments):
    """Reject bad input with a ValueError that names the bad value and what is allowed."""
    with pytest.raises(ValueError) as error:
        RewardConfig.from_dict(overrides)
    for fragment in fragments:
        assert fragment in str(error.value)


def test_contact_layout_rejects_unknown_link_class():
    """An unknown sensor link class names the sensor and the allowed classes."""
    with pytest.raises(ValueError, match=r"sensor 1 has link class 'nail'.*proximal, medial"):
        contact_layout(RewardConfig(), ["palm", "nail"])


def test_contact_layout_units_and_thumb_mask():
    """Weights become integer micro-units; only thumb sensors are in the thumb mask."""
    units, thumb = contact_layout(RewardConfig(), ["proximal", "fingertip", "thumb", "palm", "other"])
    assert units.tolist() == [650000, 400000, 650000, 400000, 150000]
    assert thumb.tolist() == [False, False, True, False, False]


def test_structured_config_round_trip():
    """Hydra-style: a structured config merged with a preset converts back to a validated object."""
    schema = OmegaConf.structured(RewardConfig)
    merged = OmegaConf.merge(schema, compose_config(["reward=euler"]).reward, {"mu": 0.5})
    cfg = OmegaConf.to_object(merged)
    assert isinstance(cfg, RewardConfig) and isinstance(cfg.contact_weights, ContactWeightsConfig)
    assert (cfg.distance, cfg.mu) == ("euler", 0.5)
    with pytest.raises(ValueError, match="'cosine'"):
        OmegaConf.to_object(OmegaConf.merge(schema, {"distance": "cosine"}))


@pytest.mark.parametrize(
    ("distance", "combine", "euler_range", "indices"),
    [
        ("dq", "l2", "pi", (0, 0, 0)),
        ("dq", "sum", "pi", (0, 1, 0)),
        ("euler", "l2", "two_pi", (1, 0, 1)),
        ("matrix", "sum", "pi", (2, 1, 0)),
    ],
)
def test_params_structs(distance, combine, euler_range, indices):
    """Selectors map to the kernel's integer codes; scales and constants are copied."""
    cfg = RewardConfig(distance=distance, combine=combine, euler_range=euler_range, psi=1.5, k=1.0)
    d = distance_params_from_config(cfg)
    assert (d.kind, d.combine, d.euler_range) == indices
    assert d.psi == pytest.approx(1.5) and d.mu == pytest.approx(0.32) and d.beta == pytest.approx(0.32)
    r = reward_params_from_config(cfg)
    assert (r.k, r.alpha, r.grasp_bonus, r.success_bonus) == (1.0, 12.0, 150.0, 300.0)
    assert r.not_maneuver_divisor == 3.0 and r.grasp_threshold_units == 400000
