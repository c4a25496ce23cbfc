"""The phased reward kernel: random batches against the float64 reference, hand-made trajectories,
and masked resets."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import warp as wp
from reference import reward_ref

from handover.kernels import (
    PHASE_NAMES,
    REWARD_TERM_NAMES,
    RewardConfig,
    contact_layout,
    create_reward_state,
    launch_compute_handover_reward,
    launch_reset_reward_state,
    reward_params_from_config,
)

from ._helpers import ALLEGRO_LAYOUT

STATE_FIELDS = ("prev_distance", "grasped", "grasp_bonus_paid", "success_bonus_paid", "slip_penalty_paid", "phase")
TERM = {name: i for i, name in enumerate(REWARD_TERM_NAMES)}
PHASE = {name: i for i, name in enumerate(PHASE_NAMES)}
SENSOR = {name: ALLEGRO_LAYOUT.index(name) for name in set(ALLEGRO_LAYOUT)}  # first slot of a class


class RewardHarness:
    """Warp buffers for ``world_count`` worlds; feeds NumPy inputs through the launch wrappers."""

    def __init__(self, world_count: int, cfg: RewardConfig, device: str):
        self.n = world_count
        self.cfg = cfg
        self.device = device
        units, thumb = contact_layout(cfg, ALLEGRO_LAYOUT)
        self.weights = units / 1e6
        self.thumb = thumb
        self.units = wp.array(units, dtype=wp.int32, device=device)
        self.thumb_mask = wp.array(thumb, dtype=wp.bool, device=device)
        self.params = reward_params_from_config(cfg)
        self.state = create_reward_state(world_count, device)
        self.reward = wp.zeros(world_count, dtype=float, device=device)
        self.terms = wp.zeros((world_count, len(REWARD_TERM_NAMES)), dtype=float, device=device)

    def _vec(self, total) -> wp.array:
        total = np.broadcast_to(np.asarray(total, dtype=np.float32), (self.n,))
        return wp.array(
            np.stack([total, np.full(self.n, 7.0), np.full(self.n, 9.0)], 1).astype(np.float32),
            dtype=wp.vec3,
            device=self.device,
        )

    def _arr(self, x, dtype) -> wp.array:
        return wp.array(np.broadcast_to(np.asarray(x), (self.n,)).copy(), dtype=dtype, device=self.device)

    def step(self, *, d, d_back, d_tgt=1.0, d_robots=1.0, d_obj=0.5, contact=None, success=False, slipped=False):
        if contact is None:
            contact = np.zeros((self.n, len(ALLEGRO_LAYOUT)), dtype=bool)
        launch_compute_handover_reward(
            hand_distance=self._vec(d),
            back_distance=self._vec(d_back),
            target_distance=self._vec(d_tgt),
            robots_distance=self._arr(d_robots, float),
            object_distance=self._arr(d_obj, float),
            contact=wp.array(np.asarray(contact, dtype=bool), dtype=wp.bool, device=self.device),
            contact_weight_units=self.units,
            contact_thumb_mask=self.thumb_mask,
            success=self._arr(success, wp.bool),
            slipped=self._arr(slipped, wp.bool),
            params=self.params,
            state=self.state,
            reward=self.reward,
            terms=self.terms,
        )
        return self.reward.numpy().copy(), self.terms.numpy().copy()

    def reset(self, mask, d):
        launch_reset_reward_state(mask=self._arr(mask, wp.bool), hand_distance=self._vec(d), state=self.state)

    def state_numpy(self) -> dict[str, np.ndarray]:
        return {f: getattr(self.state, f).numpy().copy() for f in STATE_FIELDS}

    def set_state(self, values: dict[str, np.ndarray]) -> None:
        for f, v in values.items():
            getattr(self.state, f).assign(v)


def contacts_of(*names: str, world_count: int = 1) -> np.ndarray:
    row = np.zeros((world_count, len(ALLEGRO_LAYOUT)), dtype=bool)
    for name in names:
        row[:, [i for i, n in enumerate(ALLEGRO_LAYOUT) if n == name][: names.count(name)]] = True
    return row


def random_config(rng) -> RewardConfig:
    return replace(
        RewardConfig(),
        k=float(rng.uniform(0.5, 3.0)),
        alpha=float(rng.uniform(1.0, 20.0)),
        grasp_bonus=float(rng.uniform(10.0, 200.0)),
        success_bonus=float(rng.uniform(10.0, 400.0)),
        slip_penalty=float(rng.uniform(10.0, 400.0)),
        not_maneuver_divisor=float(rng.uniform(1.5, 5.0)),
        grasp_threshold=float(rng.choice([0.3, 0.4, 0.55])),
    )


def float32_sum_tolerance(terms, axis=None):
    """Absolute tolerance for a float32 sum of ``terms``: bonuses and the slip penalty of a few hundred
    can cancel on one step, leaving a small reward whose rounding error is that of the large terms."""
    return 1e-5 + 4 * np.finfo(np.float32).eps * np.abs(np.asarray(terms, dtype=np.float64)).sum(axis=axis)


@pytest.mark.parametrize(("needs_hold", "needs_clean"), [(False, False), (True, False), (False, True)])
def test_random_steps_match_reference(rng, device, needs_hold, needs_clean):
    """Chain three steps of random inputs from a random state; compare everything with the reference."""
    n = 1024
    cfg = replace(random_config(rng), manipulation_needs_hold=needs_hold, success_bonus_needs_clean=needs_clean)
    h = RewardHarness(n, cfg, device)
    s = len(ALLEGRO_LAYOUT)
    state0 = {
        "prev_distance": np.where(rng.random(n) < 0.1, np.nan, rng.uniform(0, 2, n)).astype(np.float32),
        "grasped": rng.random(n) < 0.2,
        "grasp_bonus_paid": rng.random(n) < 0.2,
        "success_bonus_paid": rng.random(n) < 0.2,
        "slip_penalty_paid": rng.random(n) < 0.2,
        "phase": rng.integers(0, 4, n).astype(np.int32),
    }
    h.set_state(state0)
    worlds = [reward_ref.WorldState(*(v[i].item() for v in state0.values())) for i in range(n)]
    for _ in range(3):
        d = rng.uniform(0, 2, n).astype(np.float32)
        same = rng.random(n) < 0.1  # d == d_prev exactly: not approaching
        prev = h.state.prev_distance.numpy()
        d[same & ~np.isnan(prev)] = prev[same & ~np.isnan(prev)]
        inputs = {
            "d": d,
            "d_back": (d + rng.normal(0, 0.05, n)).astype(np.float32),
            "d_tgt": rng.uniform(0, 2, n).astype(np.float32),
            "d_robots": rng.uniform(0, 1, n).astype(np.float32),
            "d_obj": rng.uniform(0, 1, n).astype(np.float32),
            "contact": rng.random((n, s)) < 0.15,
            "success": rng.random(n) < 0.1,
            "slipped": rng.random(n) < 0.5,
        }
        reward, terms = h.step(**inputs)
        for i in range(n):
            r, t, worlds[i] = reward_ref.step(
                worlds[i],
                **{k: (v[i].item() if v.ndim == 1 else v[i]) for k, v in inputs.items()},
                weights=h.weights,
                thumb=h.thumb,
                cfg=cfg,
            )
            expected_terms = [t[k] for k in REWARD_TERM_NAMES]
            np.testing.assert_allclose(terms[i], expected_terms, rtol=1e-5, atol=1e-5, err_msg=f"world {i}")
            np.testing.assert_allclose(
                reward[i], r, rtol=1e-5, atol=float32_sum_tolerance(expected_terms), err_msg=f"world {i}"
            )
        np.testing.assert_array_less(np.abs(reward - terms.sum(axis=1)), float32_sum_tolerance(terms, axis=1))
        got = h.state_numpy()
        np.testing.assert_array_equal(got["prev_distance"], d)
        for f in STATE_FIELDS[1:]:
            np.testing.assert_array_equal(got[f], [getattr(w, f) for w in worlds], err_msg=f)


def test_approach_sign_and_zone(device):
    """Reward approaching inside the zone; penalise receding, the wrong side of the giver, or the
    back of the hand towards the object (divided by 3 outside the zone)."""
    cfg = RewardConfig()
    h = RewardHarness(4, cfg, device)
    d_steps = [np.array([1.0, 0.8, 1.0, 1.0]), np.array([0.9, 0.9, 0.9, 0.9]), np.array([0.8, 1.0, 0.8, 0.8])]
    h.reset(True, np.array([1.1, 0.7, 1.1, 1.1]))
    for d in d_steps:
        d_back = d + np.array([0.05, 0.05, 0.05, -0.05])  # world 3: back frame closer to the object
        d_robots = np.array([1.0, 1.0, 0.4, 1.0])  # world 2: closer to the giver than to the object
        reward, terms = h.step(d=d, d_back=d_back, d_robots=d_robots, d_obj=0.5)
        base = np.exp(-2.0 * d.astype(np.float32))
        np.testing.assert_allclose(
            terms[:, TERM["approach"]], [base[0], -base[1], -base[2] / 3, -base[3] / 3], rtol=1e-6
        )
        np.testing.assert_allclose(reward, terms[:, TERM["approach"]], rtol=0, atol=0)
        np.testing.assert_array_equal(
            h.state.phase.numpy(),
            [PHASE["approach"], PHASE["approach"], PHASE["maneuver"], PHASE["maneuver"]],
        )


def test_contacts_weight_the_approach_and_add_their_sum(device):
    """With two non-grasping contacts eta = 1/3 and c . w_c = 1.3 is added."""
    h = RewardHarness(1, RewardConfig(), device)
    h.reset(True, 1.0)
    reward, terms = h.step(d=0.5, d_back=0.6, contact=contacts_of("proximal", "medial"))
    np.testing.assert_allclose(terms[0, TERM["approach"]], np.exp(-1.0) / 3, rtol=1e-6)
    np.testing.assert_allclose(terms[0, TERM["contact"]], 1.3, rtol=1e-7)
    np.testing.assert_allclose(reward[0], np.exp(-1.0) / 3 + 1.3, rtol=1e-6)
    assert h.state.phase.numpy()[0] == PHASE["handover"]
    assert not h.state.grasped.numpy()[0]


def test_grasp_bonus_once_and_manipulation_phase_is_sticky(device):
    """Pay the grasp bonus on the first grasped step only; stay in manipulation when contacts drop."""
    cfg = RewardConfig()
    h = RewardHarness(1, cfg, device)
    h.reset(True, 1.0)
    sequence = [
        (contacts_of(), False),
        (contacts_of("thumb", "fingertip"), False),  # non-thumb sum 0.4: not a grasp
        (contacts_of("thumb", "fingertip", "other"), True),  # 0.55: grasp
        (contacts_of("thumb", "fingertip", "other"), True),
        (contacts_of(), True),  # contacts lost: grasp stays
        (contacts_of("palm"), True),
    ]
    bonuses, phases = [], []
    for step, (contact, grasped) in enumerate(sequence):
        d, d_tgt = 0.9 - 0.1 * step, 0.5
        _, terms = h.step(d=d, d_back=d + 0.1, d_tgt=d_tgt, contact=contact)
        bonuses.append(terms[0, TERM["grasp_bonus"]])
        phases.append(h.state.phase.numpy()[0])
        assert h.state.grasped.numpy()[0] == grasped
        weighted = float(contact[0] @ h.weights)
        np.testing.assert_allclose(terms[0, TERM["contact"]], weighted, rtol=1e-6)
        if grasped:
            assert terms[0, TERM["approach"]] == 0.0
            np.testing.assert_allclose(terms[0, TERM["manipulation"]], 12.0 * np.exp(-2.0 * d_tgt), rtol=1e-6)
        else:
            assert terms[0, TERM["manipulation"]] == 0.0
            assert terms[0, TERM["approach"]] > 0.0
    assert bonuses == [0.0, 0.0, 150.0, 0.0, 0.0, 0.0]
    assert phases == [PHASE["approach"], PHASE["handover"]] + [PHASE["manipulation"]] * 4


def test_manipulation_needs_hold_pays_only_steps_that_hold(device):
    """With the option, a sticky grasp whose contacts are gone earns no manipulation term; without, it does."""
    paid = {}
    for needs_hold in (False, True):
        h = RewardHarness(1, replace(RewardConfig(), manipulation_needs_hold=needs_hold), device)
        h.reset(True, 1.0)
        grip = contacts_of("thumb", "proximal")
        paid[needs_hold] = [
            h.step(d=0.3, d_back=0.4, d_tgt=0.5, contact=contact)[1][0, TERM["manipulation"]]
            for contact in (grip, contacts_of(), contacts_of("palm"), grip)
        ]
        assert h.state.grasped.numpy()[0]
    held = 12.0 * np.exp(-2.0 * 0.5)
    np.testing.assert_allclose(paid[False], [held] * 4, rtol=1e-6)
    np.testing.assert_allclose(paid[True], [held, 0.0, 0.0, held], rtol=1e-6)


def test_success_bonus_paid_once(device):
    """Pay the success bonus on the first successful step, not while success stays true."""
    h = RewardHarness(1, RewardConfig(), device)
    h.reset(True, 1.0)
    grip = contacts_of("thumb", "proximal")
    paid = [
        h.step(d=0.3, d_back=0.4, contact=grip, success=s)[1][0, TERM["success_bonus"]]
        for s in (False, True, True, False, True)
    ]
    assert paid == [0.0, 300.0, 0.0, 0.0, 0.0]


@pytest.mark.parametrize("needs_clean", [False, True])
def test_success_bonus_needs_clean_withholds_it_after_a_slip(device, needs_clean):
    """World 0 succeeds cleanly, world 1 after a slip: with ``success_bonus_needs_clean`` only world 0 is paid,
    and neither is paid on a later success step (the bonus counts as settled)."""
    h = RewardHarness(2, replace(RewardConfig(), success_bonus_needs_clean=needs_clean), device)
    h.reset(True, 1.0)
    grip = contacts_of("thumb", "proximal", world_count=2)
    paid = [h.step(d=0.3, d_back=0.4, contact=grip, success=s, slipped=[False, True])[1][:, TERM["success_bonus"]]
            for s in (False, True, True)]  # fmt: skip
    np.testing.assert_array_equal(paid, [[0.0, 0.0], [300.0, 0.0 if needs_clean else 300.0], [0.0, 0.0]])


def test_slip_penalty_once_on_the_first_slipped_step(device):
    """World 0 slips on its second step and stays slipped, world 1 never slips: only world 0 loses
    ``slip_penalty``, once; a reset lets it be subtracted again. Its default, 0, is the paper's reward."""
    assert RewardConfig().slip_penalty == 0.0
    h = RewardHarness(2, replace(RewardConfig(), slip_penalty=250.0), device)
    h.reset(True, 1.0)
    slipped = [[False, False], [True, False], [True, False], [True, False]]
    paid = [h.step(d=0.3, d_back=0.4, slipped=s)[1][:, TERM["slip_penalty"]] for s in slipped]
    np.testing.assert_array_equal(paid, [[0.0, 0.0], [-250.0, 0.0], [0.0, 0.0], [0.0, 0.0]])
    h.reset([True, False], 1.0)
    reward, terms = h.step(d=0.3, d_back=0.4, slipped=[True, True])
    np.testing.assert_array_equal(terms[:, TERM["slip_penalty"]], [-250.0, -250.0])
    np.testing.assert_allclose(reward, terms.sum(axis=1), rtol=1e-6)


def test_first_step_after_reset_compares_with_reset_distance(device):
    """d_prev is the reset state's distance: standing still is not approaching, moving closer is."""
    h = RewardHarness(2, RewardConfig(), device)
    h.reset(True, np.array([0.7, 0.7]))
    _, terms = h.step(d=np.array([0.7, 0.6]), d_back=0.9)
    np.testing.assert_allclose(terms[:, TERM["approach"]], [-np.exp(-1.4), np.exp(-1.2)], rtol=1e-6)


def test_fresh_state_is_never_approaching(device):
    """Before its first reset a world's d_prev is NaN, which never counts as approaching."""
    h = RewardHarness(1, RewardConfig(), device)
    assert np.isnan(h.state.prev_distance.numpy()[0])
    _, terms = h.step(d=0.5, d_back=0.9)
    np.testing.assert_allclose(terms[0, TERM["approach"]], -np.exp(-1.0), rtol=1e-6)


def test_masked_reset_leaves_other_worlds_bit_identical(rng, device):
    """Reset a random subset of worlds; the rest keep every bit of their state."""
    n = 512
    h = RewardHarness(n, replace(RewardConfig(), slip_penalty=100.0), device)
    h.reset(True, rng.uniform(0, 2, n))
    grip = contacts_of("thumb", "proximal", world_count=n) & (rng.random(n) < 0.5)[:, None]
    for _ in range(3):
        h.step(d=rng.uniform(0, 2, n), d_back=rng.uniform(0, 2, n), contact=grip, success=rng.random(n) < 0.3,
               slipped=rng.random(n) < 0.3)  # fmt: skip
    before = h.state_numpy()
    assert before["grasped"].any() and before["success_bonus_paid"].any() and before["slip_penalty_paid"].any()
    mask = rng.random(n) < 0.4
    reset_distance = rng.uniform(0, 2, n).astype(np.float32)
    h.reset(mask, reset_distance)
    after = h.state_numpy()
    for f in STATE_FIELDS:
        assert after[f][~mask].tobytes() == before[f][~mask].tobytes(), f
    np.testing.assert_array_equal(after["prev_distance"][mask], reset_distance[mask])
    for f in ("grasped", "grasp_bonus_paid", "success_bonus_paid", "slip_penalty_paid"):
        assert not after[f][mask].any(), f
    assert np.all(after["phase"][mask] == PHASE["maneuver"])
    # A new episode pays its bonuses again; an unfinished one does not.
    _, terms = h.step(
        d=1.0, d_back=1.1, contact=contacts_of("thumb", "proximal", world_count=n), success=True, slipped=True
    )
    np.testing.assert_array_equal(terms[:, TERM["grasp_bonus"]] > 0, mask | ~before["grasp_bonus_paid"])
    np.testing.assert_array_equal(terms[:, TERM["success_bonus"]] > 0, mask | ~before["success_bonus_paid"])
    np.testing.assert_array_equal(terms[:, TERM["slip_penalty"]] < 0, mask | ~before["slip_penalty_paid"])


def test_names_match_buffers():
    """Term and phase names are the exported tuples that size the buffers."""
    assert REWARD_TERM_NAMES == reward_ref.TERMS
    assert PHASE_NAMES == reward_ref.PHASES
    h = RewardHarness(3, RewardConfig(), "cpu")
    assert h.terms.shape == (3, len(REWARD_TERM_NAMES))


@pytest.mark.parametrize("divisor", [2.0, 5.0])
def test_not_maneuver_divisor_is_configurable(divisor, device):
    """The wrong-zone approach term is divided by the configured divisor."""
    h = RewardHarness(1, replace(RewardConfig(), not_maneuver_divisor=divisor), device)
    h.reset(True, 1.0)
    _, terms = h.step(d=0.5, d_back=0.4)  # back frame closer: m_MAN false
    np.testing.assert_allclose(terms[0, TERM["approach"]], -np.exp(-1.0) / divisor, rtol=1e-6)
