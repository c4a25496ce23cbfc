"""``build()`` reproduces the committed layers byte for byte; the public paths validate names."""

from __future__ import annotations

import pytest

from handover.assets import ASSETS_DIR, OBJECTS, ROBOTS, build, object_usd_path, robot_usd_path
from handover.assets.__main__ import main

from ._helpers import load_usd


@pytest.fixture(scope="module")
def rebuilt(tmp_path_factory):
    out = tmp_path_factory.mktemp("assets_usd")
    main(["build", "--out", str(out)])  # through the CLI, as the docs tell people to rebuild
    return out


def _files(root):
    return sorted(p.relative_to(root) for p in root.rglob("*") if p.is_file() and "visual" not in p.parts)


def test_rebuild_is_byte_identical(rebuilt):
    assert _files(rebuilt) == _files(ASSETS_DIR), "rebuild writes a different set of files"
    for rel in _files(ASSETS_DIR):
        assert (rebuilt / rel).read_bytes() == (ASSETS_DIR / rel).read_bytes(), (
            f"assets_usd/{rel} is stale: run `python -m handover.assets build` and commit the result"
        )


def test_notice_names_licences_and_commit():
    import mujoco_menagerie

    notice = (ASSETS_DIR / "NOTICE").read_text()
    assert mujoco_menagerie.commit() in notice
    for line in (
        "Copyright 2018 ROS Industrial Consortium",
        "Copyright (c) 2018, Kinova inc.",
        "Copyright (c) 2016, SimLab",
    ):
        assert line in notice
    assert notice.count("BSD-3-Clause") == 2 and "BSD-2-Clause" in notice


def test_paths_and_names():
    assert robot_usd_path("giver") == ASSETS_DIR / "giver.usda"
    assert object_usd_path("prism") == ASSETS_DIR / "objects" / "prism.usda"
    assert all(robot_usd_path(name).is_file() for name in ROBOTS)
    assert all(object_usd_path(name).is_file() for name in OBJECTS)
    with pytest.raises(ValueError, match="giver, receiver"):
        robot_usd_path("ur5e")
    with pytest.raises(ValueError, match="prism, short_prism, cylinder, short_cylinder"):
        object_usd_path("banana")


def test_visual_layer(tmp_path):
    """``--visual`` writes render layers that carry the physics layer plus mesh visuals."""
    written = build(tmp_path, visual=True)
    assert tmp_path / "visual" / "receiver.usdc" in written
    physics = load_usd(tmp_path / "receiver.usda")
    looks = load_usd(tmp_path / "visual" / "receiver.usdc")
    assert looks.body_count == physics.body_count
    assert looks.shape_count > physics.shape_count
