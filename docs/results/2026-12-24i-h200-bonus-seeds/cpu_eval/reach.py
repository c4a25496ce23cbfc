"""Can the receiver's arm put its hand frame on the cylinder's grasp frame at all, for each held-out episode's giver
start? The evaluation's giver reset bank (seed 1000, as ``handover.evaluate`` builds it), each entry's grasp frame,
and a converged IK solve of the receiver alone (``solve_palm_ik``: no collisions, joint limits kept) for the palm
pose that puts the hand frame there; each of the 1,024 episodes then by the entry its giver started from
(``outcomes.csv``'s starts against the bank's palm poses). Then the direction the receiver must come from: the angle
between the grasp frame's x (the palm normal of the grasp) and the line from the receiver's start palm to the grasp
point, and the imitation's failures by fifths of it.

``cd docs/results/2026-12-24i-h200-bonus-seeds/cpu_eval && python reach.py > reach.md``
"""

import csv
from pathlib import Path

import numpy as np
import torch
import warp as wp
from outcomes import START_COLUMNS  # this directory's
from scipy.spatial.transform import Rotation

from handover.assets import RECEIVER
from handover.sim.config import compose_config
from handover.task import make_env
from handover.task.giver_poses import robot_model, solve_palm_ik

wp.config.log_level = wp.LOG_WARNING  # no module-load lines in the Markdown

HERE = Path(__file__).parent
ACTORS = {"scripted": "ev_scripted_cylinder", "imitation": "ev_imit_cylinder", "seed 0, it 461": "ev_a461_cylinder",
          "seed 1, it 221": "ev_s1b221_cylinder"}  # fmt: skip
TOLERANCE = (0.01, 0.1)  # [m], [rad]: the scripted receiver's "aligned"
IK = {"seeds": 8, "noise": 0.5, "iterations": 60, "rng_seed": 0}


def pose(p: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, Rotation]:
    return np.asarray(p, dtype=np.float64), Rotation.from_quat(np.asarray(q, dtype=np.float64))


cfg = compose_config(["sim=cpu", "sim.num_envs=2", "object=cylinder", "task.grasp_end_inset=0.05"], "evaluate")
env = make_env(cfg)
env.restart()
views, bodies = env.task_views(), env.scene.torch_views()
base = np.asarray(env.scene.scene_cfg.receiver_base_pos)
# Frames rigid in one another, from world 0 (task views are in the receiver base frame; its rotation is the identity)
tool_p, tool_r = pose(views["tool"][0, :3] + torch.tensor(base), views["tool"][0, 3:])
hand_p, hand_r = pose(views["hand"][0, :3] + torch.tensor(base), views["hand"][0, 3:])
grasp_p, grasp_r = pose(views["grasp"][0, :3] + torch.tensor(base), views["grasp"][0, 3:])
object_q = bodies["body_q"][0, env.scene.object_body].numpy()
object_p, object_r = pose(object_q[:3], object_q[3:])
hand_in_palm = (tool_r.inv().apply(hand_p - tool_p), tool_r.inv() * hand_r)
grasp_in_object = (object_r.inv().apply(grasp_p - object_p), object_r.inv() * grasp_r)
model = robot_model(RECEIVER, base, env.scene.device)

bank_object = env.bank.object_q.numpy().astype(np.float64)
bank_r = Rotation.from_quat(bank_object[:, 3:])
goal_r = bank_r * grasp_in_object[1]
goal_p = bank_object[:, :3] + bank_r.apply(grasp_in_object[0])
palm_r = goal_r * hand_in_palm[1].inv()
palm_p = goal_p - palm_r.apply(hand_in_palm[0])
q, reached, converged = solve_palm_ik(model, RECEIVER, np.asarray(env.scene.scene_cfg.receiver_start_q), palm_p,
                                      palm_r, position_tolerance=TOLERANCE[0], rotation_tolerance=TOLERANCE[1],
                                      **IK)  # fmt: skip
position_error = np.linalg.norm(reached[:, :3] - palm_p, axis=1)

# each episode's bank entry: the nearest of the bank's sampled offsets to its recorded start (both as fractions of
# the box; the reached palm is within 1 mm and 0.01 rad of the sampled one)
half_widths = np.array([*cfg.task.giver_position_range, *cfg.task.giver_rotation_range])
bank_offset = env.bank.offset.numpy() / half_widths
outcomes = {}
for name, directory in ACTORS.items():
    with open(HERE / directory / "outcomes.csv", newline="") as f:
        outcomes[name] = list(csv.DictReader(f))
starts = np.array([[float(r[c]) for c in START_COLUMNS] for r in outcomes["imitation"]]) / half_widths
gap = np.linalg.norm(starts[:, None, :] - bank_offset[None, :, :], axis=2)
entry, nearest = gap.argmin(axis=1), gap.min(axis=1)
assert nearest.max() < 0.05, f"an episode's start is {nearest.max():.3f} box-widths from every bank entry"
reachable = converged[entry]

print(f"Receiver IK to the grasp frame of each of the {len(converged)} bank entries (tolerance {TOLERANCE[0]} m, "
      f"{TOLERANCE[1]} rad; {IK['seeds']} seeds, {IK['iterations']} iterations): {converged.sum()} converge; "
      f"palm position error median {np.median(position_error):.4f} m, max {position_error.max():.3f} m.\n")
print(f"The {len(entry)} held-out episodes start from {len(np.unique(entry))} entries; {reachable.sum()} of them "
      "from one the receiver reaches.\n")
print("| actor | total success, reachable starts | total success, unreachable starts |")
print("|---|---:|---:|")
for name, rows in outcomes.items():
    handed_over = np.array([r["outcome"] != "fail" for r in rows])
    cells = [f"{100 * handed_over[m].mean():.1f} % of {m.sum()}" if m.any() else "none"
             for m in (reachable, ~reachable)]  # fmt: skip
    print(f"| {name} | {cells[0]} | {cells[1]} |")

# The approach: how far the palm normal of the grasp turns away from the way to the grasp point
start_palm = tool_p
to_grasp = goal_p - start_palm
to_grasp /= np.linalg.norm(to_grasp, axis=1, keepdims=True)
approach = np.degrees(np.arccos(np.clip((goal_r.apply([1.0, 0.0, 0.0]) * to_grasp).sum(axis=1), -1.0, 1.0)))[entry]
rows = outcomes["imitation"]
failed = np.array([r["outcome"] == "fail" for r in rows])
no_grasp = np.array([r["ending"] == "timeout" for r in rows])
edges = np.quantile(approach, np.linspace(0.0, 1.0, 6))
fifth = np.clip(np.digitize(approach, edges[1:-1]), 0, 4)
print("\nThe imitation by the angle between the grasp's palm normal and the way from the receiver's start palm to the "
      "grasp point (fifths of the episodes):\n")
print("| angle [deg] | episodes | fails | time-outs without a grasp |")
print("|---|---:|---:|---:|")
for k in range(5):
    chosen = fifth == k
    print(f"| {edges[k]:.0f}-{edges[k + 1]:.0f} | {chosen.sum()} | {100 * failed[chosen].mean():.1f} % | "
          f"{100 * no_grasp[chosen].mean():.1f} % |")  # fmt: skip
