"""Robot and object assets: names and mounting constants, MJCF composition, USD physics layers.

``python -m handover.assets build`` regenerates ``assets_usd/`` from the menagerie models; the
layers are committed, so simulation needs neither the network nor the converter.
"""

from handover.assets.build import ASSETS_DIR, build, object_usd_path, robot_usd_path, schema_resolvers
from handover.assets.objects import OBJECT_MASS, OBJECT_PRIM, OBJECTS, object_length
from handover.assets.robots import (
    FINGER_BASE_LINKS,
    FINGERS,
    GIVER,
    HAND_ENTRY,
    HAND_JOINTS,
    HAND_MODEL,
    HAND_PREFIX,
    PALM_BODY,
    RECEIVER,
    ROBOTS,
    SENSOR_LINKS,
    RobotSpec,
)

__all__ = [
    "ASSETS_DIR",
    "FINGERS",
    "FINGER_BASE_LINKS",
    "GIVER",
    "HAND_ENTRY",
    "HAND_JOINTS",
    "HAND_MODEL",
    "HAND_PREFIX",
    "OBJECTS",
    "OBJECT_MASS",
    "OBJECT_PRIM",
    "PALM_BODY",
    "RECEIVER",
    "ROBOTS",
    "SENSOR_LINKS",
    "RobotSpec",
    "build",
    "object_length",
    "object_usd_path",
    "robot_usd_path",
    "schema_resolvers",
]
