"""Float64 reference of one phased-reward step (TASK.md §6), one world at a time.

Deliberately a plain per-world loop with exact rational contact sums, so it shares no structure
with the batched kernel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from reference.contacts_ref import exact

TERMS = ("approach", "contact", "manipulation", "grasp_bonus", "success_bonus", "slip_penalty")
PHASES = ("maneuver", "approach", "handover", "manipulation")


@dataclass(frozen=True)
class WorldState:
    prev_distance: float = math.nan
    grasped: bool = False
    grasp_bonus_paid: bool = False
    success_bonus_paid: bool = False
    slip_penalty_paid: bool = False
    phase: int = 0


def reset(state: WorldState, distance: float) -> WorldState:
    return WorldState(prev_distance=distance)


def step(state: WorldState, *, d, d_back, d_tgt, d_robots, d_obj, contact, weights, thumb, success, slipped, cfg):
    """Return (reward, terms dict, new state) for one world.

    ``cfg`` needs k, alpha, grasp_bonus, success_bonus, not_maneuver_divisor, grasp_threshold,
    manipulation_needs_hold, success_bonus_needs_clean, slip_penalty.
    """
    active = [bool(c) for c in contact]
    count = sum(active)
    weighted = sum((exact(w) for a, w in zip(active, weights, strict=True) if a), start=exact(0.0))
    nonthumb = sum(
        (exact(w) for a, w, t in zip(active, weights, thumb, strict=True) if a and not t), start=exact(0.0)
    )
    thumb_on = any(a and t for a, t in zip(active, thumb, strict=True))
    grasp_now = thumb_on and nonthumb > exact(cfg.grasp_threshold)

    m_man = d_robots > d_obj and d_back > d
    approaching = d < state.prev_distance  # False when prev is NaN
    grasped = state.grasped or grasp_now

    terms = dict.fromkeys(TERMS, 0.0)
    terms["contact"] = float(weighted)
    if grasped:
        if grasp_now or not cfg.manipulation_needs_hold:
            terms["manipulation"] = cfg.alpha * math.exp(-cfg.k * d_tgt)
    else:
        m = 1.0 if (approaching and m_man) else -1.0
        value = m * math.exp(-cfg.k * d) / (1.0 + count)
        terms["approach"] = value if m_man else value / cfg.not_maneuver_divisor
    paid_grasp = state.grasp_bonus_paid
    if grasped and not paid_grasp:
        terms["grasp_bonus"] = cfg.grasp_bonus
        paid_grasp = True
    paid_success = state.success_bonus_paid
    if success and not paid_success:
        if not (cfg.success_bonus_needs_clean and slipped):
            terms["success_bonus"] = cfg.success_bonus
        paid_success = True
    paid_slip = state.slip_penalty_paid
    if slipped and not paid_slip:
        terms["slip_penalty"] = -cfg.slip_penalty
        paid_slip = True

    if grasped:
        phase = PHASES.index("manipulation")
    elif count > 0:
        phase = PHASES.index("handover")
    elif m_man:
        phase = PHASES.index("approach")
    else:
        phase = PHASES.index("maneuver")
    new_state = replace(
        state,
        prev_distance=d,
        grasped=grasped,
        grasp_bonus_paid=paid_grasp,
        success_bonus_paid=paid_success,
        slip_penalty_paid=paid_slip,
        phase=phase,
    )
    return sum(terms.values()), terms, new_state
