"""Fixtures of the asset tests: each robot loaded into Newton from its USD layer and from MJCF.

The MJCF side needs the menagerie (``MENAGERIE_ROOT`` pointing at an offline copy, or the
package's download cache).
"""

from __future__ import annotations

import pytest

from handover.assets import ROBOTS, robot_usd_path
from handover.assets.compose import compose_robot, composed_xml

from ._helpers import RobotPair, imported, load_usd, new_builder


@pytest.fixture(scope="module", params=sorted(ROBOTS))
def robot_pair(request) -> RobotPair:
    """The robot from ``assets_usd/`` and from the composed MJCF (both with self collisions off
    as the scene uses them)."""
    name = request.param
    mj = compose_robot(ROBOTS[name]).compile()
    mjcf = new_builder()
    mjcf.add_mjcf(composed_xml(ROBOTS[name]), enable_self_collisions=False)
    return RobotPair(
        name=name,
        mj=mj,
        usd=imported(load_usd(robot_usd_path(name)), mj, name),
        mjcf=imported(mjcf, mj, None),
    )
