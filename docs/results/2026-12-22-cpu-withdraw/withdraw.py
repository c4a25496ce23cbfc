"""The scripted receiver pulling the object out along its own axis before it carries it to the target:
``python withdraw.py CLEAR OBJECT [OVERRIDES...]`` (192 worlds, each world's first episode; CLEAR [m]).

While carrying, as long as the giver's palm lies less than CLEAR along the object's axis from the grasp frame
(the grasp frame's y points from it towards the object's centre, so towards the giver's hand), the hand's goal
is 5 cm further down that axis, with the grasp frame's orientation, instead of the target: the object slides out
of the giver's fingers lengthwise, the way they do not block, instead of being pulled back through them.
A hypothesis test, not a controller: it reads the giver's palm from the env (the policy observations hold it
only with ``task.giver_obs``), and a CLEAR the object never reaches keeps it withdrawing to the time-out.
CLEAR 0 is the receiver as is. The palm's place along the axis at reset is printed first; that extra reset draws
other giver poses than the sibling scripts' (CLEAR 0: 101 successes here, 117 in carry_delay.py 0)."""

import collections
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "2026-12-21-cpu-failures"))
from prototype import expert_env, first_episode_labels

from handover import rotations as rot
from handover import scripted

clear, object_name, overrides = float(sys.argv[1]), sys.argv[2], sys.argv[3:]
_, env, receiver = expert_env(object_name, overrides, worlds=192)
giver = env.task_views()["giver"]  # giver palm (p, q xyzw) in the receiver base frame, as the grasp frame
hand_goal = scripted.ScriptedReceiver._hand_goal


def withdrawing_hand_goal(self, phase, depth, hand_p, aim_p, grasp_p, grasp_q, target):
    goal_p, goal_q = hand_goal(self, phase, depth, hand_p, aim_p, grasp_p, grasp_q, target)
    axis = rot.quat_apply(grasp_q, grasp_q.new_tensor([[0.0, 1.0, 0.0]]))
    palm_along_axis = ((giver[:, :3].to(grasp_p) - grasp_p) * axis).sum(dim=1)
    withdraw = ((phase == scripted.CARRY) & (palm_along_axis < clear)).unsqueeze(1)
    return torch.where(withdraw, hand_p - 0.05 * axis, goal_p), torch.where(withdraw, grasp_q, goal_q)


scripted.ScriptedReceiver._hand_goal = withdrawing_hand_goal
env.reset()
views = env.task_views()
axis0 = rot.quat_apply(views["grasp"][:, 3:].double(), torch.tensor([[0.0, 1.0, 0.0]], dtype=torch.float64))
along0 = ((giver[:, :3].double() - views["grasp"][:, :3].double()) * axis0).sum(dim=1)
print(f"palm along the axis at reset: median {along0.median():.3f} m, {along0.min():.3f}-{along0.max():.3f}")
labels = first_episode_labels(env, scripted.ScriptedPolicy(env, receiver))
print(sys.argv[1:], dict(sorted(collections.Counter(labels).items())))
