"""Why the scripted receiver's cylinder episodes end without a grasp: ``python not_grasped.py OBJECT [OVERRIDES]``.

192 worlds, each world's first episode (the draws of ``2026-12-21-cpu-inset/scripted_endings.py``). Per world it
keeps the furthest phase the receiver reached (approach, close, carry), its steps in the carry while the env has
not yet seen a grasp, and the most contacts the env's grasp rule saw (thumb sensors touching; the non-thumb
weighted sum, TASK.md §6: grasp = thumb and sum > 0.4). Printed for every ending, as counts and medians."""

import collections
import statistics
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "2026-12-21-cpu-failures"))
from prototype import expert_env, record_phases

from handover import scripted
from handover.kernels import episode as ek

phases = record_phases()
_, env, receiver = expert_env(sys.argv[1], sys.argv[2:], worlds=192)
THUMB = torch.from_numpy(env._contact_thumb.numpy())  # the env's grasp rule: its thumb mask and weights
NON_THUMB_WEIGHT = torch.from_numpy(env._contact_units.numpy() * 1e-6).float() * ~THUMB
policy = scripted.ScriptedPolicy(env, receiver)
views = env.task_views()
n = env.num_envs
furthest = torch.zeros(n, dtype=torch.int64)
carry_before_grasp = torch.zeros(n, dtype=torch.int64)
most_thumbs = torch.zeros(n, dtype=torch.int64)
most_non_thumb = torch.zeros(n)
first = torch.zeros(n, dtype=torch.int32)
grasped_last = torch.zeros(n, dtype=torch.bool)
obs = env.reset()["policy"]
for _ in range(env.max_episode_length):
    actions = policy(obs)
    pending = first == 0
    now = phases["last"].cpu()
    furthest[pending] = torch.maximum(furthest, now)[pending]
    carry_before_grasp[pending & (now == scripted.CARRY) & ~views["grasped"].cpu()] += 1
    out, _, dones, _ = env.step(actions)
    obs = out["policy"]
    contact = views["contact"].cpu()
    still = pending & (dones.cpu() == 0)  # an ending step shows the reset state
    most_thumbs[still] = torch.maximum(most_thumbs, (contact & THUMB).sum(1))[still]
    most_non_thumb[still] = torch.maximum(most_non_thumb, (contact.float() * NON_THUMB_WEIGHT).sum(1))[still]
    grasped_last[still] = views["grasped"].cpu()[still]
    ended = pending & (dones.cpu() > 0)
    first[ended] = views["outcome"].cpu()[ended].to(first.dtype)


def ending(w):
    bits = int(first[w])
    if bits & ek.OUTCOME_SUCCESS:
        return "success"
    if bits & ek.OUTCOME_TIMEOUT:
        return "timeout after grasp" if grasped_last[w] else "timeout not grasped"
    if bits & ek.OUTCOME_DROP:
        return "drop after grasp" if grasped_last[w] else "drop"
    return "other"


groups = collections.defaultdict(list)
for w in range(n):
    groups[ending(w)].append(w)
names = ("approach", "close", "carry")
print(sys.argv[1:])
for label, worlds in sorted(groups.items()):
    reached = collections.Counter(names[int(furthest[w])] for w in worlds)
    print(f"{label}: {len(worlds)} | furthest phase {dict(reached)} | carry steps before the grasp, median "
          f"{statistics.median(int(carry_before_grasp[w]) for w in worlds)}, worlds with any "
          f"{sum(int(carry_before_grasp[w]) > 0 for w in worlds)} | most thumb sensors touching, median "
          f"{statistics.median(int(most_thumbs[w]) for w in worlds)}, "
          f"none {sum(int(most_thumbs[w]) == 0 for w in worlds)}"
          f" | most non-thumb sum, median {statistics.median(float(most_non_thumb[w]) for w in worlds):.2f}")
    if label == "timeout not grasped":
        for w in worlds:
            print(f"  world {w}: furthest {names[int(furthest[w])]}, carry before grasp {int(carry_before_grasp[w])}, "
                  f"thumbs {int(most_thumbs[w])}, non-thumb {float(most_non_thumb[w]):.2f}")
