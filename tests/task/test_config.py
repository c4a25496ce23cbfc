"""Env config errors name the offending key before anything is built."""

from __future__ import annotations

import numpy as np
import pytest

from ._helpers import env_cfg


def test_defaults_mirror_the_yaml():
    from handover.task import TaskConfig, env_config

    cfg = env_config(env_cfg())
    assert cfg.task.log_interval == 1  # no agent config: read every step
    assert cfg.task.tool_rotation_step == pytest.approx(8.5 * 3.141592653589793 / 180)
    assert [set(s) for s in cfg.task.synergies] == [{"thj0", "ffj1", "mfj1", "rfj1"}, {"ffj2", "mfj2", "rfj2", "thj2"},
                                                    {"ffj3", "mfj3", "rfj3", "thj3"}]  # fmt: skip
    with_agent = env_config({**env_cfg(), "agent": {"num_steps_per_env": 24}})
    assert with_agent.task.log_interval == 24
    assert TaskConfig.__dataclass_fields__.keys() >= set(env_cfg()["task"])


def test_the_training_slip_is_the_evaluations_interpenetration():
    """task.slip_speed and slip_window default to the thresholds the evaluation judges by."""
    from omegaconf import OmegaConf

    from handover.sim.config import compose_config
    from handover.task import env_config

    thresholds = OmegaConf.to_container(compose_config([]).eval.thresholds)
    task = env_config(env_cfg()).task
    assert (task.slip_speed, task.slip_window) == (thresholds["interpenetration_speed"], thresholds["speed_window"])


@pytest.mark.parametrize(
    ("object_name", "offset"),
    [("prism", -0.175), ("cylinder", -0.175), ("short_prism", -0.125), ("short_cylinder", -0.125)],
)
def test_grasp_end_inset_replaces_the_grasp_offset_on_every_object(object_name, offset):
    """TASK.md §4's 0.175 m from the centre on every object; with the inset, 5 cm inside the lower end face of
    each (TASK.md §7 lengths 0.45 and 0.35 m)."""
    from handover.task import env_config

    assert env_config(env_cfg(object_name=object_name)).object.grasp_offset == -0.175
    inset = env_config(env_cfg(object_name=object_name, grasp_end_inset=0.05))
    assert inset.object.grasp_offset == pytest.approx(offset)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda c: c["task"].update(bogus=1), r"unknown TaskConfig keys \['bogus'\]"),
        (lambda c: c["task"]["synergies"][0].update(thumb=0.1), "unknown hand joint 'thumb'"),
        (lambda c: c["task"]["hand_fixed_q"].update(ffj1=0.0), r"\['ffj1'\] are both fixed and moved"),
        (lambda c: c["task"].update(grasp_frame_quat=[1.0, 1.0, 0.0, 0.0]), "unit quaternion"),
        (lambda c: c["task"].update(log_interval=0), "log_interval must be null or a positive integer"),
        (lambda c: c["task"].update(giver_release_speed=0.0), r"giver_release_speed must be a number > 0 \[rad/s\]"),
        (lambda c: c["task"].update(object_max_distance=float("nan")), r"object_max_distance must be a number > 0"),
        (lambda c: c["task"].update(object_max_distance=".inf"), r"got '\.inf' \(on the command line: inf, not"),
        (lambda c: c["task"].update(grasp_end_inset=-0.01), r"null or a number in \[0, 0\.225\]"),
        (lambda c: c["task"].update(grasp_end_inset=0.3), r"grasp_end_inset .* length of prism\), got 0\.3"),
        (lambda c: c["task"].update(grasp_end_inset="5cm"), r"got '5cm'"),
        (lambda c: c["task"].update(slip_speed=0.0), r"slip_speed must be a number > 0 \[m/s\] \(inf: never slipped"),
        (lambda c: c["task"].update(slip_window=float("inf")), r"slip_window must be a finite .* got inf"),
        (lambda c: c["task"].update(slip_window="0.1"), r"slip_window .* got '0\.1'"),
        (lambda c: c["perturbation"].update(name="shaking"), "allowed: none, moving_giver"),
        (lambda c: c["object"].update(axial_symmetry=-1), r"object.axial_symmetry must be an integer >= 0 .*got -1"),
        (lambda c: c["object"].update(axial_symmetry=2.5), r"object.axial_symmetry .* got 2.5"),
        (lambda c: c.pop("reward"), r"lacks the groups \['reward'\]"),
    ],
)
def test_bad_config_fails_clearly(edit, message):
    from handover.task import env_config

    cfg = env_cfg()
    edit(cfg)
    with pytest.raises(ValueError, match=message):
        env_config(cfg)


@pytest.mark.parametrize(("object_name", "turns"), [("prism", 4), ("short_prism", 4), ("cylinder", 0),
                                                     ("short_cylinder", 0)])  # fmt: skip
def test_symmetric_grasp_takes_the_grasp_frame_by_the_objects_symmetry(object_name, turns):
    """With ``task.symmetric_grasp`` the observed grasp frame is the object's fixed one turned about the long axis
    by one of the object's symmetries, the one nearest the hand frame: its rotation distance to the hand never
    exceeds the fixed frame's, its origin does not move, and the turn is a multiple of a quarter (prisms)."""
    from scipy.spatial.transform import Rotation

    from handover.task import make_env

    fixed, turned = (make_env(env_cfg(num_envs=8, object_name=object_name, symmetric_grasp=s)) for s in (False, True))
    assert (fixed._params.grasp_symmetry, turned._params.grasp_symmetry) == (1, turns)
    views = [env.task_views() for env in (fixed, turned)]
    np.testing.assert_allclose(views[0]["hand"].numpy(), views[1]["hand"].numpy(), atol=1e-6)  # same episodes
    grasp_fixed, grasp_turned = (v["grasp"].numpy().astype(np.float64) for v in views)
    np.testing.assert_allclose(grasp_turned[:, :3], grasp_fixed[:, :3], atol=1e-6)
    assert (views[1]["hand_distance"][:, 2] <= views[0]["hand_distance"][:, 2] + 1e-5).all()
    # the turn, in the fixed grasp frame, is about the object's long axis (the grasp frame's y)
    turn = (Rotation.from_quat(grasp_fixed[:, 3:]).inv() * Rotation.from_quat(grasp_turned[:, 3:])).as_rotvec()
    np.testing.assert_allclose(turn[:, [0, 2]], 0.0, atol=1e-4)
    if turns:
        quarters = turn[:, 1] / (np.pi / 2)
        np.testing.assert_allclose(quarters, np.round(quarters), atol=1e-4)
