"""Several objects as one env (``objects=[...]``): each object's worlds behave exactly as in an env of their
own, the episode statistics merge per object, and bad input is refused by name."""

from __future__ import annotations

import pytest
import torch

from handover.sim.config import compose_config
from handover.task import make_env
from handover.task.multi_object import MultiObjectEnv, object_configs

from ._helpers import env_cfg

STEPS = 40
WORLDS = 2
OBJECTS = ("cylinder", "short_prism")


def single_env(name: str, curriculum: str = "none", **task):
    return make_env(env_cfg(num_envs=WORLDS, seed=5, object_name=name, curriculum=curriculum, **task))


def test_object_configs_swap_the_object_group_only():
    cfg = compose_config(["objects=[cylinder,short_prism]", "num_envs=3"], "imitate")
    configs = object_configs(cfg)
    assert list(configs) == ["cylinder", "short_prism"]
    for name, object_cfg in configs.items():
        assert object_cfg.object == compose_config([f"object={name}"], "imitate").object
        assert object_cfg.num_envs == 3 and object_cfg.scripted == cfg.scripted
        assert list(object_cfg.objects) == [], "each object's config is a single-object one"
    assert cfg.object.name == "prism" and list(cfg.objects) == list(OBJECTS), "the caller's config is left alone"
    assert list(object_configs(compose_config([], "imitate"))) == ["prism"]


def test_object_overrides_apply_to_every_object():
    """``object.mass=0.1`` with a list gives every object that mass; each keeps its own calibrated grasp."""
    cfg = compose_config(["objects=[cylinder,short_prism]", "object.mass=0.1"], "imitate")
    for name, object_cfg in object_configs(cfg).items():
        preset = compose_config([f"object={name}"], "imitate").object
        assert object_cfg.object.mass == 0.1 and object_cfg.object.name == name
        assert object_cfg.object.giver_hand_q == preset.giver_hand_q != cfg.object.giver_hand_q


@pytest.mark.parametrize(("objects", "message"), [
    ("[prism,sphere]", r"object 'sphere' is not one of cylinder, prism, short_cylinder, short_prism"),
    ("[prism,prism]", r"objects=\['prism', 'prism'\] names an object twice"),
])  # fmt: skip
def test_object_configs_refuse_bad_lists(objects, message):
    with pytest.raises(ValueError, match=message):
        object_configs(compose_config([f"objects={objects}"]))


def test_each_object_steps_as_in_an_env_of_its_own(rng):
    short = {"episode_length": STEPS // 2}  # time-outs at the latest, so that the statistics have episodes
    multi = MultiObjectEnv({name: single_env(name, **short) for name in OBJECTS})
    alone = [single_env(name, **short) for name in OBJECTS]
    assert multi.num_envs == WORLDS * len(OBJECTS) and multi.num_actions == 9
    assert torch.equal(multi.get_observations()["policy"],
                       torch.cat([env.get_observations()["policy"] for env in alone]))  # fmt: skip
    ended = torch.zeros(multi.num_envs, dtype=torch.bool)
    for _ in range(STEPS):
        actions = torch.as_tensor(rng.uniform(-1.0, 1.0, (multi.num_envs, 9)), dtype=torch.float32)
        obs, rewards, dones, extras = multi.step(actions)
        parts = [env.step(a) for env, a in zip(alone, actions.split(WORLDS), strict=True)]
        assert torch.equal(obs["policy"], torch.cat([p[0]["policy"] for p in parts]))
        assert torch.equal(rewards, torch.cat([p[1] for p in parts]))
        assert torch.equal(dones, torch.cat([p[2] for p in parts]))
        assert torch.equal(extras["time_outs"], torch.cat([p[3]["time_outs"] for p in parts]))
        ended |= dones.bool()
        logs = {name: p[3]["log"] for name, p in zip(OBJECTS, parts, strict=True) if "log" in p[3]}
        assert ("log" in extras) == bool(logs)
        for key in {key for log in logs.values() for key in log}:
            values = [log[key] for log in logs.values() if key in log]
            assert extras["log"][key] == pytest.approx(sum(values) / len(values))
            for name, log in logs.items():
                assert (f"/{name}{key}" in extras["log"]) == (key in log)
    assert ended.all(), "every world's episode ended, so the merged statistics above were exercised"
    assert torch.equal(multi.episode_length_buf, torch.cat([env.episode_length_buf for env in alone]))


def test_episode_lengths_are_assigned_per_object():
    multi = MultiObjectEnv({name: single_env(name) for name in OBJECTS})
    lengths = torch.tensor([3, 1, 4, 1], dtype=multi.episode_length_buf.dtype)
    multi.episode_length_buf = lengths  # as RSL-RL's init_at_random_ep_len does
    assert torch.equal(multi.episode_length_buf, lengths)
    assert multi.envs["short_prism"].episode_length_buf.tolist() == [4, 1]


def test_state_goes_to_its_object_or_to_every_object():
    multi = MultiObjectEnv({name: single_env(name, curriculum="giver_box") for name in OBJECTS})
    saved = {"curriculum": "giver_box", "curriculum_level": 0.25}
    multi.load_state_dict({"cylinder": saved})
    assert multi.state_dict() == {"cylinder": saved, "short_prism": {**saved, "curriculum_level": 0.1}}
    multi.load_state_dict({**saved, "curriculum_level": 0.5})  # a single-object run's checkpoint
    assert multi.state_dict() == {name: {**saved, "curriculum_level": 0.5} for name in OBJECTS}


def test_bad_actions_and_mismatched_envs_are_refused():
    multi = MultiObjectEnv({name: single_env(name) for name in OBJECTS})
    before = multi.get_observations()["policy"]
    with pytest.raises(ValueError, match=r"shape \(num_envs, num_actions\) = \(4, 9\), got \(2, 9\)"):
        multi.step(torch.zeros(WORLDS, 9))
    assert torch.equal(multi.get_observations()["policy"], before), "a refused step changes nothing"
    with pytest.raises(ValueError, match=r"object 'short_prism': .* episode length.* differ from the first"):
        MultiObjectEnv({"cylinder": single_env("cylinder"),
                        "short_prism": single_env("short_prism", episode_length=99)})  # fmt: skip
    with pytest.raises(ValueError, match="at least one object"):
        MultiObjectEnv({})


def test_make_env_builds_one_env_per_listed_object():
    cfg = compose_config(["sim=cpu", f"num_envs={WORLDS}", "task.bank_size=128", f"objects=[{','.join(OBJECTS)}]"])
    from handover.runner import settle_sim

    settle_sim(cfg)
    env = make_env(cfg)
    assert isinstance(env, MultiObjectEnv) and list(env.envs) == list(OBJECTS)
    assert [e.cfg.object.name for e in env.envs.values()] == list(OBJECTS)
    assert env.num_envs == WORLDS * len(OBJECTS) and env.get_observations().batch_size == torch.Size([4])
    assert set(env.cfg) == set(OBJECTS) and env.cfg["cylinder"]["object"]["name"] == "cylinder"


def test_object_group_tells_each_objects_worlds_apart():
    """With ``task.object_obs=true`` each object's block of worlds carries its own ``object`` row, in order."""
    from handover.task.env import object_features

    multi = MultiObjectEnv({name: single_env(name, object_obs=True) for name in OBJECTS})
    rows = torch.tensor([object_features(name) for name in OBJECTS]).repeat_interleave(WORLDS, dim=0)
    torch.testing.assert_close(multi.get_observations()["object"], rows)
    torch.testing.assert_close(multi.step(torch.zeros(multi.num_envs, 9))[0]["object"], rows)
