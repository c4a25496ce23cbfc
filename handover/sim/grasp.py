"""Calibrate the giver's grasp on an object: ``python -m handover.sim.grasp prism``.

The reset places the object rigidly in the closed giver hand, so the hand angles and the object's
pose in the palm must be a rest state of the simulation, or the object jumps at every reset. This
tool starts from the values in ``conf/object/<name>.yaml``; where the file has no targets yet it
targets ``squeeze`` rad past the angles on the flexion joints (so the hand keeps gripping). It lets
one world settle for ``seconds`` with gravity, and
repeats from the settled state until the object stops moving; it prints the YAML block to paste.
"""

from __future__ import annotations

import argparse

import numpy as np
import warp as wp
import yaml

from handover.assets.robots import HAND_JOINTS
from handover.sim.config import ObjectConfig, SceneConfig, SimConfig, compose_config, node_to


def calibrate_giver_grasp(obj: ObjectConfig, *, squeeze: float, seconds: float, rounds: int) -> dict:
    """Settle the grasp ``rounds`` times; returns the new ObjectConfig fields and each round's drift [m]."""
    from handover.sim.scene import HandoverScene

    cfg = compose_config(["sim=cpu"])
    sim = node_to(SimConfig, cfg.sim, num_envs=1)
    scene = HandoverScene(sim, node_to(SceneConfig, cfg.scene), obj)
    if not obj.giver_hand_target:  # keep existing targets so that a rerun converges instead of creeping
        obj.giver_hand_target = {n: round(q + squeeze if n[-1] in "123" else q, 4) for n, q in obj.giver_hand_q.items()}
    views = scene.torch_views()
    drifts = []
    for _ in range(rounds):
        q = scene.home_joint_q()
        scene.reset_all_worlds(q, scene.home_target_q(q))
        start = views["body_q"][0, scene.object_body, :3].numpy().copy()
        for _ in range(round(seconds / sim.control_dt)):
            scene.step()
        body_q = views["body_q"][0].numpy()
        drifts.append(float(np.linalg.norm(body_q[scene.object_body, :3] - start)))
        palm = wp.transform(*body_q[scene.giver.palm_body])
        in_palm = wp.transform_inverse(palm) * wp.transform(*body_q[scene.object_body])
        obj.pos_in_giver_palm = tuple(round(float(x), 4) for x in in_palm.p)
        obj.quat_in_giver_palm = tuple(round(float(x), 4) for x in wp.normalize(in_palm.q))
        angles = views["joint_q"][0, scene.giver.hand_coords].numpy()
        obj.giver_hand_q = {n: round(float(a), 4) for n, a in zip(HAND_JOINTS, angles, strict=True)}
    return {
        "giver_hand_target": obj.giver_hand_target,
        "giver_hand_q": obj.giver_hand_q,
        "pos_in_giver_palm": list(obj.pos_in_giver_palm),
        "quat_in_giver_palm": list(obj.quat_in_giver_palm),
        "drift_per_round_m": drifts,
    }


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("object", help="object name, e.g. prism")
    parser.add_argument("--squeeze", type=float, default=0.1, help="targets past the contact angles [rad]")
    parser.add_argument("--seconds", type=float, default=1.0, help="settling time per round [s]")
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args(argv)
    obj = node_to(ObjectConfig, compose_config([f"object={args.object}"]).object)
    result = calibrate_giver_grasp(obj, squeeze=args.squeeze, seconds=args.seconds, rounds=args.rounds)
    print(yaml.safe_dump(result, default_flow_style=None, sort_keys=False, width=120))


if __name__ == "__main__":
    main()
