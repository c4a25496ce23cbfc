"""Names and mounting constants of the two robots: the one place they are written down.

Every other module refers to links, joints and frames through these names. Mounting transforms
are in the parent frame, positions in [m], quaternions in MuJoCo's (w, x, y, z) order because
they are fed to ``mujoco.MjSpec`` (conversion to Warp's (x, y, z, w) happens in the USD writer).
"""

from __future__ import annotations

from dataclasses import dataclass

HAND_MODEL = "wonik_allegro"
HAND_ENTRY = "left_hand"  # the paper uses left-hand Allegro kinematics on both robots

# Allegro palm frame (menagerie): +z runs along the fingers, +x is the palm normal (fingers curl
# towards +x), the knuckle row lies along y with the index finger (and the thumb) at -y.
PALM_BODY = "palm"
HAND_PREFIX = "hand/"

FINGERS = ("ff", "mf", "rf", "th")
"""Index, middle, ring, thumb: the order of the paper's joint numbering (ff = joints 0-3 ...)."""

HAND_JOINTS = tuple(f"{finger}j{k}" for finger in FINGERS for k in range(4))
"""The 16 hand joints in the paper's order (ff 0-3, mf 4-7, rf 8-11, th 12-15)."""

FINGER_BASE_LINKS = ("ff_proximal", "mf_proximal", "rf_proximal")
"""Links whose mean position is the *back frame* origin (TASK.md §6: the three finger bases)."""

SENSOR_LINKS = (
    "palm",
    "ff_base", "ff_proximal", "ff_medial", "ff_distal", "ff_tip",
    "mf_base", "mf_proximal", "mf_medial", "mf_distal", "mf_tip",
    "rf_base", "rf_proximal", "rf_medial", "rf_distal", "rf_tip",
    "th_base", "th_proximal", "th_medial", "th_distal", "th_tip",
)  # fmt: skip
"""Receiver-hand links that carry a Boolean contact sensor against the object (TASK.md §6)."""


@dataclass(frozen=True)
class RobotSpec:
    """How one robot is composed: a menagerie arm with the Allegro hand on its flange."""

    name: str
    """Label of the composed robot (also the USD file stem)."""
    arm_model: str
    """mujoco-menagerie robot name of the arm."""
    arm_entry: str
    """Entry point (MJCF file stem) of the arm model."""
    flange_site: str
    """Arm site the hand is mounted on (its +z points out of the flange)."""
    arm_joints: tuple[str, ...]
    """Arm joint names, base to flange."""
    hand_mount_pos: tuple[float, float, float] = (0.0, 0.0, 0.095)
    """Palm origin in the flange frame [m]: the palm's wrist face (palm z = -0.095) sits on the flange."""
    hand_mount_quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    """Palm orientation in the flange frame (w, x, y, z): palm z along the flange axis."""

    @property
    def hand_joints(self) -> tuple[str, ...]:
        return tuple(HAND_PREFIX + j for j in HAND_JOINTS)

    def hand_link(self, link: str) -> str:
        return HAND_PREFIX + link


GIVER = RobotSpec(
    name="giver",
    arm_model="universal_robots_ur5e",
    arm_entry="ur5e",
    flange_site="attachment_site",
    arm_joints=(
        "shoulder_pan_joint",
        "shoulder_lift_joint",
        "elbow_joint",
        "wrist_1_joint",
        "wrist_2_joint",
        "wrist_3_joint",
    ),
)

RECEIVER = RobotSpec(
    name="receiver",
    arm_model="kinova_gen3",
    arm_entry="gen3",
    # Gen3's tool interface: 61.5 mm below the bracelet, z pointing out of the arm.
    flange_site="pinch_site",
    arm_joints=tuple(f"joint_{i}" for i in range(1, 8)),
)

ROBOTS = {robot.name: robot for robot in (GIVER, RECEIVER)}

MAX_HULL_VERTICES = 64
"""Vertex budget of the collision hulls of mesh colliders (the Gen3 links): Newton's default
(``newton.Mesh.MAX_HULL_VERTICES``, also PhysX's). MuJoCo's own hull at this budget keeps 96-99 %
of the full hull's volume on the Gen3; an unlimited hull has 300-1000 vertices per link."""
