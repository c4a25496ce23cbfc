"""Which giver hand bodies touch the object while the scripted receiver holds it at the target:
``python giver_bodies.py OBJECT`` (96 worlds, steps 150 to the time-out; counts contact-steps per body)."""

import collections
import sys

import numpy as np
from prototype import expert_env

from handover.scripted import ScriptedPolicy
from handover.sim.contacts import ROLE_GIVER_HAND, ROLE_OBJECT

cfg, env, receiver = expert_env(sys.argv[1], [], worlds=96)
scene, contacts = env.scene, env.scene.contacts
views, bodies = env.task_views(), scene.torch_views()
obs = env.reset()["policy"]
policy = ScriptedPolicy(env, receiver)
role = scene._shape_role.numpy()
shape_body, shape_world = scene.model.shape_body.numpy(), scene.model.shape_world.numpy()
pair = {int(ROLE_GIVER_HAND), int(ROLE_OBJECT)}
touches, worlds = collections.Counter(), set()
for step in range(env.max_episode_length - 1):
    out, _, _, _ = env.step(policy(obs))
    obs = out["policy"]
    if step < 150:
        continue
    held_at_target = views["grasped"].bool() & (views["target_distance"][:, 1] < cfg.task.success_distance)
    stuck = (held_at_target & (bodies["giver_object_force"] > 0)).numpy()
    n = int(contacts.rigid_contact_count.numpy()[0])
    s0, s1 = contacts.rigid_contact_shape0.numpy()[:n], contacts.rigid_contact_shape1.numpy()[:n]
    force = np.linalg.norm(scene.observables.contact_f.numpy()[:n, :3], axis=1)
    for a, b, f in zip(s0, s1, force, strict=True):
        w = max(shape_world[a], shape_world[b])
        if {role[a], role[b]} == pair and w >= 0 and stuck[w] and f > 0:
            giver_shape = a if role[a] == ROLE_GIVER_HAND else b
            touches[scene.model.body_label[shape_body[giver_shape]].split("/")[-1]] += 1
            worlds.add(int(w))
print(sys.argv[1], "worlds:", len(worlds), "giver hand bodies in contact (contact-steps):", touches.most_common())
