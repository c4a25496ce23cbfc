"""The vectorised scene on Warp's CPU device: determinism, masked resets, contact sensing, the hold."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import torch

CONF = Path(__file__).resolve().parents[2] / "conf"
WORLDS = 4


def _configs(object_name: str = "prism", **sim_overrides):
    from handover.sim.config import ObjectConfig, SceneConfig, SimConfig, compose_config, node_to

    cfg = compose_config(["sim=cpu", f"object={object_name}"])
    return (
        node_to(SimConfig, cfg.sim, num_envs=WORLDS, **sim_overrides),
        node_to(SceneConfig, cfg.scene),
        node_to(ObjectConfig, cfg.object),
    )


@pytest.fixture(scope="module")
def scene():
    from handover.sim.scene import HandoverScene

    return HandoverScene(*_configs())


def _reset_all(scene, q=None, target=None):
    q = scene.home_joint_q() if q is None else q
    target = scene.home_target_q(q) if target is None else target
    scene.reset_all_worlds(q, target)


def test_worlds_started_equal_stay_equal(scene):
    _reset_all(scene)
    views = scene.torch_views()
    for _ in range(20):
        scene.step()
    body_q = views["body_q"].numpy()
    np.testing.assert_array_equal(body_q, np.broadcast_to(body_q[:1], body_q.shape))
    assert np.isfinite(body_q).all()


def test_masked_reset_restores_masked_worlds_only(scene):
    _reset_all(scene)
    views = scene.torch_views()
    home_body_q = views["body_q"].numpy().copy()
    # Drive the receivers away so every world has moved.
    target = views["joint_target_q"]
    target[:, scene.receiver.arm_coords] += 0.3
    for _ in range(10):
        scene.step()
    moved = views["body_q"].numpy().copy()
    moved_q = views["joint_q"].numpy().copy()
    assert np.abs(moved - home_body_q).max() > 1e-3
    # Per-episode solver counters: a reset zeroes those of the reset worlds only.
    counters = [views["overflow_count"], views["iteration_limit_count"]]
    for counter in counters:
        counter[:] = torch.arange(1, WORLDS + 1, dtype=torch.int32)

    mask = np.array([True, False, True, False])
    scene.reset_mask.assign(mask)
    scene.reset_worlds()
    for counter in counters:
        np.testing.assert_array_equal(counter.numpy(), np.where(mask, 0, np.arange(1, WORLDS + 1)))
    after = views["body_q"].numpy()
    np.testing.assert_array_equal(after[~mask], moved[~mask])  # untouched, bit for bit
    np.testing.assert_array_equal(views["joint_q"].numpy()[~mask], moved_q[~mask])
    np.testing.assert_allclose(after[mask], home_body_q[mask], atol=1e-6)
    assert (views["joint_qd"].numpy()[mask] == 0).all()


@pytest.mark.parametrize("object_name", ["prism", "short_prism", "cylinder", "short_cylinder"])
def test_giver_holds_object_for_three_seconds(object_name):
    from handover.sim.scene import HandoverScene

    scene = HandoverScene(*_configs(object_name))
    _reset_all(scene)
    views = scene.torch_views()
    start = views["body_q"][:, scene.object_body, :3].numpy().copy()
    steps = round(3.0 / scene.sim_cfg.control_dt)
    for _ in range(steps):
        scene.step()
    drift = np.linalg.norm(views["body_q"][:, scene.object_body, :3].numpy() - start, axis=1)
    assert drift.max() < 0.005, drift
    assert (views["giver_object_force"].numpy() > 0).all()
    assert (views["overflow_count"].numpy() == 0).all()


@pytest.mark.parametrize("printed", [False, True])
def test_iteration_limits_are_counted_and_printed_only_on_request(printed, capfd):
    """With one solver and one line-search iteration every world stops at a limit within a few steps: the
    scene counts those steps either way, and MuJoCo-Warp prints them only with ``print_iteration_limits``."""
    import ctypes

    from handover.sim.scene import HandoverScene

    sim, scene_cfg, obj = _configs()
    sim.solver = replace(sim.solver, iterations=1, ls_iterations=1, print_iteration_limits=printed)
    scene = HandoverScene(sim, scene_cfg, obj)
    _reset_all(scene)
    capfd.readouterr()
    for _ in range(5):
        scene.step()
    ctypes.CDLL(None).fflush(None)  # the kernels' printf writes through C stdio
    limited = scene.torch_views()["iteration_limit_count"].numpy()
    notices = capfd.readouterr().out.count("iterations limit reached")
    assert (limited > 0).all()
    if printed:
        assert notices >= limited.sum()  # a step can stop at both limits: two lines
    else:
        assert notices == 0


def test_object_on_ground_reads_its_weight():
    from handover.sim.scene import HandoverScene

    sim, scene_cfg, obj = _configs()
    obj.mass = 0.1
    scene = HandoverScene(sim, scene_cfg, obj)
    q = scene.home_joint_q()
    # Lay the prism flat on the ground, clear of both robots (half height 0.0175 m).
    q[scene.object_coords] = [-0.5, 0.6, 0.0175, 0.0, 0.70710678, 0.0, 0.70710678]
    _reset_all(scene, q)
    for _ in range(60):
        scene.step()
    weight = obj.mass * 9.81
    np.testing.assert_allclose(scene.torch_views()["object_ground_force"].numpy(), weight, rtol=2e-2)


def test_no_self_contacts_at_home_pose(scene):
    _reset_all(scene)
    scene.step()
    n = int(scene.contacts.rigid_contact_count.numpy()[0])
    s0 = scene.contacts.rigid_contact_shape0.numpy()[:n]
    s1 = scene.contacts.rigid_contact_shape1.numpy()[:n]
    force = np.linalg.norm(scene.observables.contact_f.numpy()[:n, :3], axis=1)
    body = scene.model.shape_body.numpy()
    labels = scene.model.body_label

    def robot(shape: int) -> str:
        if shape < 0 or body[shape] < 0:
            return "ground"
        return labels[body[shape]].strip("/").split("/")[0]

    self_contacts = [
        (a, b) for a, b, f in zip(s0, s1, force, strict=True) if f > 0 and robot(a) == robot(b) != "object"
    ]
    assert not self_contacts


def test_robot_frictions_reach_the_solver_geoms():
    """``sim.giver_friction`` and ``sim.receiver_friction`` set every shape of their robot, the object keeps
    ``object.friction``, in the MuJoCo model that decides the contacts."""
    from handover.sim.scene import HandoverScene

    sim, scene_cfg, obj = _configs(giver_friction=0.3, receiver_friction=1.7)
    scene = HandoverScene(sim, scene_cfg, obj)
    geom_to_shape = scene.solver.mjc_geom_to_newton_shape.numpy()[0]
    friction = scene.solver.mjw_model.geom_friction.numpy().reshape(-1, len(geom_to_shape), 3)[0, :, 0]
    body = scene.model.shape_body.numpy()
    labels = scene.model.body_label
    expected = {"giver": 0.3, "receiver": 1.7, "object": obj.friction}
    seen = set()
    for geom, shape in enumerate(geom_to_shape):
        if shape < 0 or body[shape] < 0:  # the ground
            continue
        part = labels[body[shape]].strip("/").split("/")[0]
        np.testing.assert_allclose(friction[geom], expected[part], rtol=1e-6, err_msg=labels[body[shape]])
        seen.add(part)
    assert seen == set(expected)
    with pytest.raises(ValueError, match=r"sim.giver_friction must be a friction coefficient >= 0, got -0.5"):
        _configs(giver_friction=-0.5)


def _object_contact_points(scene) -> int:
    """Contact points of the object's shapes after one step from the home pose (the giver holding it)."""
    _reset_all(scene)
    scene.step()
    n = int(scene.contacts.rigid_contact_count.numpy()[0])
    pairs = np.stack([scene.contacts.rigid_contact_shape0.numpy()[:n], scene.contacts.rigid_contact_shape1.numpy()[:n]])
    body = scene.model.shape_body.numpy()  # -1: the ground
    object_shapes = np.flatnonzero((body >= 0) & (body % scene.bodies_per_world == scene.object_body))
    return int(np.isin(pairs, object_shapes).any(axis=0).sum())


def test_multiccd_gives_the_held_cylinder_more_contact_points():
    """A cylinder in the giver's box-shaped finger links touches each at one point; ``sim.solver.multiccd``
    gives such face pairs several, and clears MuJoCo's flag that disables them."""
    import mujoco

    from handover.sim.scene import HandoverScene

    points = {}
    for multiccd in (False, True):
        sim, scene_cfg, obj = _configs("cylinder")
        sim.solver = replace(sim.solver, multiccd=multiccd)
        scene = HandoverScene(sim, scene_cfg, obj)
        disabled = scene.solver.mjw_model.opt.disableflags & int(mujoco.mjtDisableBit.mjDSBL_MULTICCD)
        assert bool(disabled) != multiccd
        points[multiccd] = _object_contact_points(scene)
    assert points[False] >= WORLDS  # every world holds its cylinder
    assert points[True] > points[False], points


def test_graph_replay_matches_eager_stepping():
    from handover.sim.scene import HandoverScene

    eager = HandoverScene(*_configs(use_graph=False))
    graph = HandoverScene(*_configs(use_graph=True))
    for s in (eager, graph):
        _reset_all(s)
        for _ in range(5):
            s.step()
    np.testing.assert_allclose(graph.torch_views()["body_q"].numpy(), eager.torch_views()["body_q"].numpy(),
                               atol=1e-6)  # fmt: skip


def test_bad_world_count_and_object_name_fail_clearly():
    from handover.sim.config import ObjectConfig
    from handover.sim.scene import HandoverScene

    sim, scene_cfg, obj = _configs()
    sim.num_envs = 0
    with pytest.raises(ValueError, match="num_envs must be a positive integer, got 0"):
        HandoverScene(sim, scene_cfg, obj)
    with pytest.raises(ValueError, match=r"'sphere'.*prism.*short_prism.*cylinder.*short_cylinder"):
        ObjectConfig(name="sphere")


def test_torch_views_share_memory_and_survive_steps_and_resets(scene):
    """The captured graph binds buffer addresses: views must alias the Warp arrays for good."""
    views = scene.torch_views()
    pointers = {name: view.data_ptr() for name, view in views.items()}
    _reset_all(scene)
    scene.step()
    assert {name: view.data_ptr() for name, view in scene.torch_views().items()} == pointers
    assert views["body_q"].data_ptr() == scene.state.body_q.ptr
    views["joint_target_q"][0, scene.receiver.arm_coords[0]] = 0.123
    assert scene.control.joint_target_q.numpy()[scene.receiver.arm_coords[0]] == np.float32(0.123)


def test_config_rejects_unknown_keys_and_builds_nested_sections():
    from handover.sim.config import DriveConfig, SimConfig, SolverConfig, from_dict

    drive = {"stiffness": 1, "damping": 2, "effort": 3}
    cfg = from_dict(SimConfig, {"solver": {"nconmax": 77}, "receiver_hand_drive": drive})
    assert isinstance(cfg.solver, SolverConfig) and cfg.solver.nconmax == 77
    assert isinstance(cfg.receiver_hand_drive, DriveConfig) and cfg.receiver_hand_drive.effort == 3
    with pytest.raises(ValueError, match=r"unknown SolverConfig keys \['ncon_max'\]; allowed: .*'nconmax'"):
        from_dict(SimConfig, {"solver": {"ncon_max": 1}})
