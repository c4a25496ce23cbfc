"""Receiver reach and start pose: ``python -m handover.task.placement [--start X Y Z] [overrides]``.

Builds the giver reset bank of the composed config (Hydra overrides of ``conf/train.yaml``, e.g.
``scene.receiver_base_pos=[-1.1,0,0]``) and prints the share of its grasp poses on which the receiver
can put its hand frame (converged IK from several seeds). With ``--start`` it solves
``scene.receiver_start_q`` for a start palm at that world position, oriented as at the nominal grasp
(``task.grasp_frame_quat``: palm towards the giver), and prints the hand frame's distance to the
nominal grasp frame.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys

import numpy as np
import warp as wp
from scipy.spatial.transform import Rotation

from handover.assets import FINGER_BASE_LINKS, RECEIVER
from handover.sim.scene import HandoverScene
from handover.task.config import EnvConfig, env_config
from handover.task.giver_poses import (
    GiverPoseBank,
    body_poses,
    build_giver_pose_bank,
    robot_model,
    solve_palm_ik,
)


def hand_in_palm(bodies: dict[str, np.ndarray], hand_frame_offset) -> np.ndarray:
    """Hand frame origin in the receiver palm frame: the finger-base mean plus ``task.hand_frame_offset``."""
    palm = bodies["palm"]
    knuckles = np.mean([bodies[name][:3] for name in FINGER_BASE_LINKS], axis=0)
    return Rotation.from_quat(palm[3:]).inv().apply(knuckles - palm[:3]) + np.asarray(hand_frame_offset)


class ReceiverIK:
    """Converged IK of the receiver's palm, seeded at ``scene.receiver_start_q`` (``args``: the CLI options)."""

    def __init__(self, env: EnvConfig, args: argparse.Namespace):
        self.env, self.args = env, args
        self.model = robot_model(RECEIVER, env.scene.receiver_base_pos, wp.get_device("cpu"))
        self.hand_offset = hand_in_palm(body_poses(self.model, RECEIVER, env.scene.receiver_start_q),
                                        env.task.hand_frame_offset)  # fmt: skip

    def solve(self, palm_p: np.ndarray, palm_r: Rotation) -> tuple[np.ndarray, np.ndarray]:
        """Arm joints (K, 7) for K palm poses, and whether each is reached within the tolerances."""
        a = self.args
        q, _, reached = solve_palm_ik(self.model, RECEIVER, self.env.scene.receiver_start_q, palm_p, palm_r,
                                      seeds=a.seeds, noise=a.noise, iterations=a.iterations, rng_seed=self.env.seed,
                                      position_tolerance=a.position_tolerance,
                                      rotation_tolerance=a.rotation_tolerance)  # fmt: skip
        return q, reached

    def grasp_reach(self, bank: GiverPoseBank) -> np.ndarray:
        """Whether the hand frame reaches each bank entry's grasp frame, shape (K,)."""
        object_q = bank.object_q.numpy()
        object_r = Rotation.from_quat(object_q[:, 3:])
        grasp_r = object_r * Rotation.from_quat(self.env.task.grasp_frame_quat)
        grasp_p = object_q[:, :3] + object_r.apply([0.0, 0.0, self.env.object.grasp_offset])
        # The hand frame has the palm's orientation: the palm goal is the grasp frame moved back by the offset.
        return self.solve(grasp_p - grasp_r.apply(self.hand_offset), grasp_r)[1]


def giver_bank(env: EnvConfig) -> GiverPoseBank:
    """The reset bank of ``env`` (built on a one-world CPU scene)."""
    sim = dataclasses.replace(env.sim, num_envs=1, device="cpu")
    return build_giver_pose_bank(HandoverScene(sim, env.scene, env.object), env.task, env.seed)


def report_reach(env: EnvConfig, args: argparse.Namespace) -> None:
    bank, ik, scene = giver_bank(env), ReceiverIK(env, args), env.scene
    reached = ik.grasp_reach(bank)
    print(f"giver base {list(scene.giver_base_pos)}: bank rejection {100 * bank.rejection_rate:.1f} % "
          f"of {bank.sampled}")  # fmt: skip
    print(f"receiver base {list(scene.receiver_base_pos)}: reaches {100 * reached.mean():.1f} % of the "
          f"{len(reached)} grasp poses")  # fmt: skip
    if args.start is not None:
        q, ok = ik.solve(np.array([args.start]), Rotation.from_quat([env.task.grasp_frame_quat]))
        palm = body_poses(ik.model, RECEIVER, q[0])["palm"]
        hand = palm[:3] + Rotation.from_quat(palm[3:]).apply(ik.hand_offset)
        home_r = Rotation.from_quat(bank.home_palm.q)  # the giver palm at home holds the object upright
        nominal_grasp = np.asarray(bank.home_palm.p) + home_r.apply(env.object.pos_in_giver_palm)
        nominal_grasp[2] += env.object.grasp_offset
        print(f"start palm {args.start}: {'reached' if ok[0] else 'NOT reached'}, hand frame "
              f"{np.linalg.norm(hand - nominal_grasp):.3f} m from the nominal grasp frame")  # fmt: skip
        print(f"receiver_start_q: [{', '.join(f'{x:.4f}' for x in q[0])}]")


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--start", type=float, nargs=3, metavar=("X", "Y", "Z"), help="start palm position [m]")
    p.add_argument("--seeds", type=int, default=4, help="IK seeds: receiver_start_q and noisy copies")
    p.add_argument("--noise", type=float, default=0.5, help="std of the noisy seeds [rad]")
    p.add_argument("--iterations", type=int, default=40)
    p.add_argument("--position-tolerance", type=float, default=0.005, help="[m]")
    p.add_argument("--rotation-tolerance", type=float, default=0.05, help="[rad]")
    return p


def main(argv: list[str] | None = None) -> None:
    from handover.sim.config import compose_config

    args, overrides = parser().parse_known_args(sys.argv[1:] if argv is None else argv)
    report_reach(env_config(compose_config(["sim=cpu", *overrides])), args)


if __name__ == "__main__":
    main()
