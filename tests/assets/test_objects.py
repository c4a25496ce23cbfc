"""The object layers load as one free rigid body with the right shape, size and mass."""

from __future__ import annotations

import newton
import numpy as np
import pytest

from handover.assets import OBJECT_MASS, OBJECT_PRIM, OBJECTS, object_usd_path

from ._helpers import load_usd


def test_objects_are_the_four_of_the_task():
    assert list(OBJECTS) == ["prism", "short_prism", "cylinder", "short_cylinder"]
    assert OBJECT_MASS == pytest.approx(0.25e-3)


@pytest.mark.parametrize("name", list(OBJECTS))
def test_object_layer(name):
    spec = OBJECTS[name]
    b = load_usd(object_usd_path(name))
    assert b.body_count == 1 and b.body_label[0] == f"/{OBJECT_PRIM}"
    assert b.joint_count == 1 and b.joint_type[0] == newton.JointType.FREE
    assert b.body_mass[0] == pytest.approx(OBJECT_MASS, rel=1e-6)
    np.testing.assert_allclose(b.body_com[0], 0.0, atol=1e-12)
    (shape,) = range(b.shape_count)
    assert b.shape_flags[shape] & newton.ShapeFlags.COLLIDE_SHAPES
    assert b.shape_material_mu[shape] == pytest.approx(1.0)
    np.testing.assert_allclose(b.shape_transform[shape], [0, 0, 0, 0, 0, 0, 1], atol=1e-12)
    tensor = np.asarray(b.body_inertia[0], float).reshape(3, 3)
    inertia = np.diag(tensor)
    if spec["shape"] == "box":
        assert b.shape_type[shape] == newton.GeoType.BOX
        np.testing.assert_allclose(b.shape_scale[shape], np.array(spec["size"]) / 2, rtol=1e-6)
        x, y, z = spec["size"]
        expected = OBJECT_MASS / 12 * np.array([y * y + z * z, x * x + z * z, x * x + y * y])
    else:
        assert b.shape_type[shape] == newton.GeoType.CYLINDER  # along local z
        np.testing.assert_allclose(b.shape_scale[shape][:2], [spec["radius"], spec["length"] / 2], rtol=1e-6)
        r, h = spec["radius"], spec["length"]
        side = OBJECT_MASS * (3 * r * r + h * h) / 12
        expected = np.array([side, side, OBJECT_MASS * r * r / 2])
    np.testing.assert_allclose(inertia, expected, rtol=1e-6)
    assert np.count_nonzero(tensor - np.diag(inertia)) == 0  # principal axes are the body axes
