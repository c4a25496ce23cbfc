"""The phased handover reward of TASK.md §6 as one kernel, one thread per world.

Per policy step and world (current step's poses and contacts; the authors' code lagged one step):

* m_MAN = (d_ROBOTS > d_OBJ) and (d_BACK > d);  m = 2 [(d < d_prev) and m_MAN] - 1;
  eta = 1 / (1 + number of contacts);
* grasp (sticky for the episode) once a thumb sensor touches and the non-thumb weighted sum is
  strictly above ``grasp_threshold``; the step on which it first holds already counts as grasped
  and pays ``grasp_bonus`` once;
* before the grasp: r = m eta exp(-k d) [/ not_maneuver_divisor when m_MAN is false] + c . w_c;
* after the grasp:  r = alpha exp(-k d_TGT) + c . w_c; with ``manipulation_needs_hold`` the first
  term only on steps whose own contacts meet the grasp condition (beyond the paper);
* ``success_bonus`` once per episode, on the first step whose ``success`` flag is set; with
  ``success_bonus_needs_clean`` not if the object has ``slipped`` through the giver's fingers (beyond the paper);
* ``-slip_penalty`` once per episode, on the first step whose ``slipped`` flag is set (beyond the paper: where
  the slip happens, some 45-65 steps before the success whose bonus ``success_bonus_needs_clean`` withholds).

The reward is the sum of the terms in :data:`REWARD_TERM_NAMES`, written per world. The kernel
owns a :class:`RewardState`; reset it for finished worlds with :func:`launch_reset_reward_state`,
which sets d_prev to the distance of the reset state, so a world that does not move on its first
step is not rewarded as approaching. A fresh state holds d_prev = NaN, which never compares as
approaching, until its first reset.
"""

from __future__ import annotations

from dataclasses import dataclass

import warp as wp

from handover.kernels.config import RewardConfig
from handover.kernels.contacts import contact_grasp, contact_tally, units_to_weight

REWARD_TERM_NAMES = ("approach", "contact", "manipulation", "grasp_bonus", "success_bonus", "slip_penalty")
"""Column names of the ``terms`` buffer; their sum is the reward."""

PHASE_NAMES = ("maneuver", "approach", "handover", "manipulation")
"""Values of ``RewardState.phase``: not grasped and m_MAN false / m_MAN true and no contact /
not grasped with at least one contact / grasped."""

TERM_APPROACH = wp.constant(0)
TERM_CONTACT = wp.constant(1)
TERM_MANIPULATION = wp.constant(2)
TERM_GRASP_BONUS = wp.constant(3)
TERM_SUCCESS_BONUS = wp.constant(4)
TERM_SLIP_PENALTY = wp.constant(5)
PHASE_MANEUVER = wp.constant(0)
PHASE_APPROACH = wp.constant(1)
PHASE_HANDOVER = wp.constant(2)
PHASE_MANIPULATION = wp.constant(3)


@wp.struct
class RewardParams:
    """Reward constants, passed by value to the kernel (re-capture a graph after a change)."""

    k: wp.float32
    """Decay rate in exp(-k d) [-]."""
    alpha: wp.float32
    """Weight of the manipulation reward [-]."""
    grasp_bonus: wp.float32
    """One-time grasp bonus [-]."""
    success_bonus: wp.float32
    """One-time success bonus [-]."""
    not_maneuver_divisor: wp.float32
    """Divisor of the approach term when m_MAN is false [-]."""
    manipulation_needs_hold: wp.int32
    """1: the manipulation term only on steps that meet the grasp condition themselves."""
    success_bonus_needs_clean: wp.int32
    """1: no success bonus for a success after a slip."""
    slip_penalty: wp.float32
    """Subtracted once, on the step the object first slips through the giver's fingers [-]."""
    grasp_threshold_units: wp.int32
    """Grasp threshold on the non-thumb weighted contact sum, in micro-units."""


def reward_params_from_config(cfg: RewardConfig) -> RewardParams:
    """Build the :class:`RewardParams` struct of a validated :class:`RewardConfig`."""
    params = RewardParams()
    params.k = cfg.k
    params.alpha = cfg.alpha
    params.grasp_bonus = cfg.grasp_bonus
    params.success_bonus = cfg.success_bonus
    params.not_maneuver_divisor = cfg.not_maneuver_divisor
    params.manipulation_needs_hold = int(cfg.manipulation_needs_hold)
    params.success_bonus_needs_clean = int(cfg.success_bonus_needs_clean)
    params.slip_penalty = cfg.slip_penalty
    params.grasp_threshold_units = cfg.grasp_threshold_units
    return params


@dataclass
class RewardState:
    """Per-world reward state, each array of shape (world_count,), owned by the reward kernel."""

    prev_distance: wp.array
    """d_{t-1}, the total hand distance of the previous step, float32."""
    grasped: wp.array
    """Sticky grasp flag, bool."""
    grasp_bonus_paid: wp.array
    """Grasp bonus already paid this episode, bool."""
    success_bonus_paid: wp.array
    """Success bonus already paid this episode, bool."""
    slip_penalty_paid: wp.array
    """Slip penalty already subtracted this episode, bool."""
    phase: wp.array
    """Phase of the last step, int32, index into :data:`PHASE_NAMES`."""


def create_reward_state(world_count: int, device: wp.DeviceLike = None) -> RewardState:
    """Allocate a :class:`RewardState`: d_prev = NaN, flags false, phase ``maneuver``."""
    return RewardState(
        prev_distance=wp.full(world_count, float("nan"), dtype=wp.float32, device=device),
        grasped=wp.zeros(world_count, dtype=wp.bool, device=device),
        grasp_bonus_paid=wp.zeros(world_count, dtype=wp.bool, device=device),
        success_bonus_paid=wp.zeros(world_count, dtype=wp.bool, device=device),
        slip_penalty_paid=wp.zeros(world_count, dtype=wp.bool, device=device),
        phase=wp.zeros(world_count, dtype=wp.int32, device=device),
    )


@wp.kernel
def compute_handover_reward(
    hand_distance: wp.array[wp.vec3],
    back_distance: wp.array[wp.vec3],
    target_distance: wp.array[wp.vec3],
    robots_distance: wp.array[float],
    object_distance: wp.array[float],
    contact: wp.array2d[wp.bool],
    contact_weight_units: wp.array[wp.int32],
    contact_thumb_mask: wp.array[wp.bool],
    success: wp.array[wp.bool],
    slipped: wp.array[wp.bool],
    params: RewardParams,
    # state, read and updated in place
    prev_distance: wp.array[float],
    grasped: wp.array[wp.bool],
    grasp_bonus_paid: wp.array[wp.bool],
    success_bonus_paid: wp.array[wp.bool],
    slip_penalty_paid: wp.array[wp.bool],
    phase: wp.array[wp.int32],
    # outputs
    reward: wp.array[float],
    terms: wp.array2d[float],
):
    """One reward step of every world; see the module docstring for the maths."""
    i = wp.tid()
    tally = contact_tally(contact, i, contact_weight_units, contact_thumb_mask)
    contact_term = units_to_weight(tally[0])
    d = hand_distance[i][0]

    m_man = robots_distance[i] > object_distance[i] and back_distance[i][0] > d
    # NaN (a state never reset) compares false: not approaching.
    approaching = d < prev_distance[i]
    grasp_now = contact_grasp(tally, params.grasp_threshold_units)
    is_grasped = grasped[i] or grasp_now

    approach_term = 0.0
    manipulation_term = 0.0
    if is_grasped:
        if grasp_now or params.manipulation_needs_hold == 0:
            manipulation_term = params.alpha * wp.exp(-params.k * target_distance[i][0])
    else:
        m = -1.0
        if approaching and m_man:
            m = 1.0
        eta = 1.0 / (1.0 + float(tally[1]))
        approach_term = m * eta * wp.exp(-params.k * d)
        if not m_man:
            approach_term = approach_term / params.not_maneuver_divisor

    grasp_term = 0.0
    if is_grasped and not grasp_bonus_paid[i]:
        grasp_term = params.grasp_bonus
        grasp_bonus_paid[i] = True
    success_term = 0.0
    if success[i] and not success_bonus_paid[i]:
        if params.success_bonus_needs_clean == 0 or not slipped[i]:
            success_term = params.success_bonus
        success_bonus_paid[i] = True
    slip_term = 0.0
    if slipped[i] and not slip_penalty_paid[i]:
        slip_term = -params.slip_penalty
        slip_penalty_paid[i] = True

    current_phase = PHASE_MANEUVER
    if is_grasped:
        current_phase = PHASE_MANIPULATION
    elif tally[1] > 0:
        current_phase = PHASE_HANDOVER
    elif m_man:
        current_phase = PHASE_APPROACH

    grasped[i] = is_grasped
    prev_distance[i] = d
    phase[i] = current_phase
    terms[i, TERM_APPROACH] = approach_term
    terms[i, TERM_CONTACT] = contact_term
    terms[i, TERM_MANIPULATION] = manipulation_term
    terms[i, TERM_GRASP_BONUS] = grasp_term
    terms[i, TERM_SUCCESS_BONUS] = success_term
    terms[i, TERM_SLIP_PENALTY] = slip_term
    reward[i] = approach_term + contact_term + manipulation_term + grasp_term + success_term + slip_term


@wp.kernel
def reset_reward_state(
    mask: wp.array[wp.bool],
    hand_distance: wp.array[wp.vec3],
    # outputs
    prev_distance: wp.array[float],
    grasped: wp.array[wp.bool],
    grasp_bonus_paid: wp.array[wp.bool],
    success_bonus_paid: wp.array[wp.bool],
    slip_penalty_paid: wp.array[wp.bool],
    phase: wp.array[wp.int32],
):
    """Start a new episode in the worlds where ``mask`` is true; others are left untouched."""
    i = wp.tid()
    if not mask[i]:
        return
    prev_distance[i] = hand_distance[i][0]
    grasped[i] = False
    grasp_bonus_paid[i] = False
    success_bonus_paid[i] = False
    slip_penalty_paid[i] = False
    phase[i] = PHASE_MANEUVER


def launch_compute_handover_reward(
    *,
    hand_distance: wp.array,
    back_distance: wp.array,
    target_distance: wp.array,
    robots_distance: wp.array,
    object_distance: wp.array,
    contact: wp.array,
    contact_weight_units: wp.array,
    contact_thumb_mask: wp.array,
    success: wp.array,
    slipped: wp.array,
    params: RewardParams,
    state: RewardState,
    reward: wp.array,
    terms: wp.array,
) -> None:
    """Launch :func:`compute_handover_reward`; updates ``state`` in place. No host synchronisation.

    Args:
        hand_distance: d(hand frame, grasp frame), ``wp.vec3`` (total, translation [m], rotation),
            shape (world_count,), e.g. from ``launch_compute_reward_distances``.
        back_distance: d(back frame, grasp frame), same layout.
        target_distance: d(grasp frame, receiver start tool pose), same layout.
        robots_distance: receiver-knuckle-mean to giver-knuckle-mean distance [m], shape (world_count,).
        object_distance: receiver-knuckle-mean to object-centre distance [m], shape (world_count,).
        contact: contact Booleans c, bool, shape (world_count, S).
        contact_weight_units: sensor weights in micro-units, int32, shape (S,).
        contact_thumb_mask: true for thumb sensors, bool, shape (S,).
        success: handover success this step (TASK.md §9), bool, shape (world_count,).
        slipped: the object slipped through the giver's fingers this episode, bool, shape (world_count,)
            (``handover.kernels.episode.track_giver_slip``).
        params: from :func:`reward_params_from_config`.
        state: per-world :class:`RewardState`, read and written.
        reward: output reward [-], float32, shape (world_count,).
        terms: output terms, float32, shape (world_count, len(REWARD_TERM_NAMES)).
    """
    wp.launch(
        compute_handover_reward,
        dim=hand_distance.shape[0],
        inputs=[
            hand_distance,
            back_distance,
            target_distance,
            robots_distance,
            object_distance,
            contact,
            contact_weight_units,
            contact_thumb_mask,
            success,
            slipped,
            params,
            state.prev_distance,
            state.grasped,
            state.grasp_bonus_paid,
            state.success_bonus_paid,
            state.slip_penalty_paid,
            state.phase,
        ],
        outputs=[reward, terms],
        device=hand_distance.device,
    )


def launch_reset_reward_state(*, mask: wp.array, hand_distance: wp.array, state: RewardState) -> None:
    """Launch :func:`reset_reward_state`. No host synchronisation.

    Args:
        mask: worlds to reset, bool, shape (world_count,) (device-side, graph-capturable).
        hand_distance: d(hand frame, grasp frame) of the reset state, ``wp.vec3``, shape
            (world_count,); its total becomes d_prev of the first step.
        state: the :class:`RewardState` to reset in place.
    """
    wp.launch(
        reset_reward_state,
        dim=mask.shape[0],
        inputs=[mask, hand_distance],
        outputs=[
            state.prev_distance,
            state.grasped,
            state.grasp_bonus_paid,
            state.success_bonus_paid,
            state.slip_penalty_paid,
            state.phase,
        ],
        device=mask.device,
    )
