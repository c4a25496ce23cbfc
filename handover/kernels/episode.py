"""Warp kernels of the episode logic: end conditions, the giver slip, statistics, reset draws, the moving giver.

One thread per world, no host synchronisation: everything here runs inside the captured step.
Episode statistics are summed on the device into ``log_sum`` / ``log_count`` (one slot per key of
:data:`EPISODE_LOG_KEYS`); the host reads and clears them every ``task.log_interval`` steps.
"""

from __future__ import annotations

import warp as wp

from handover.kernels import REWARD_TERM_NAMES
from handover.kernels.task_frames import TaskParams, quat_from_euler_xyz

OUTCOME_SUCCESS = wp.constant(1)
OUTCOME_DROP = wp.constant(2)
OUTCOME_TOOL_LOW = wp.constant(4)
OUTCOME_TOOL_FAST = wp.constant(8)
OUTCOME_RECEIVER_GROUND = wp.constant(16)
OUTCOME_TIMEOUT = wp.constant(32)
OUTCOME_NONFINITE = wp.constant(64)
OUTCOME_GRASPED = wp.constant(128)
"""Not an ending: the (sticky) grasp holds at this step."""
OUTCOME_OBJECT_LOST = wp.constant(256)
"""Beyond TASK.md §9: the grasp frame left the workspace (``task.object_max_distance`` from the target)."""
TERMINAL = wp.constant(1 + 2 + 4 + 8 + 16 + 64 + 256)
"""Outcome bits that end an episode as a terminal state (not a time-out)."""
ENDING = wp.constant(1 + 2 + 4 + 8 + 16 + 32 + 64 + 256)

EPISODE_LOG_KEYS = (
    "/episode/success",
    "/episode/grasp",
    "/episode/drop",
    "/episode/timeout",
    "/episode/fail_tool_low",
    "/episode/fail_tool_fast",
    "/episode/fail_receiver_ground",
    "/episode/fail_object_lost",
    "/episode/nonfinite_resets",
    "/episode/length",
    "/episode/time_to_grasp",
    "/episode/final_distance",
    "/episode/final_distance_translation",
    "/episode/final_distance_rotation",
    "/episode/final_target_distance",
    "/episode/final_target_distance_translation",
    "/episode/final_target_distance_rotation",
    "/episode/contact_overflows",
    "/episode/iteration_limit_steps",
    "/episode/drop_after_grasp",
    "/episode/timeout_giver_touching",
    "/episode/slipped_success",
    "/episode/return",
    *(f"/reward/{term}" for term in REWARD_TERM_NAMES),
)
"""Per-episode statistics, averaged over the episodes that ended since the last read. Flags are
rates; ``length`` and ``time_to_grasp`` (grasped episodes only) are in seconds; distances are the
last step's d(hand, grasp) and d(grasp, target) (total, translation [m], rotation); ``/reward/*``
are the episode sums of each reward term; ``contact_overflows`` and ``iteration_limit_steps`` count the
episode's physics steps that dropped contacts/constraints and that stopped unconverged at an iteration
limit; ``drop_after_grasp`` is the share of episodes dropped once the grasp held (the rest of ``drop`` fell
before any grasp, out of the giver's hand); ``timeout_giver_touching`` the share that timed out with the object
held at the target and the giver still touching it (the §9 success waiting only for the release);
``slipped_success`` the share that succeeded after the object slipped through the giver's fingers (``slipped`` of
:func:`track_giver_slip`: what the evaluation calls an indetermination by interpenetration). Non-finite episodes
count only in ``nonfinite_resets``."""

LOG_FLAGS = wp.constant(0)  # success, grasp, drop, timeout, four fails, nonfinite: slots 0-8
LOG_LENGTH = wp.constant(EPISODE_LOG_KEYS.index("/episode/length"))
LOG_TIME_TO_GRASP = wp.constant(EPISODE_LOG_KEYS.index("/episode/time_to_grasp"))
LOG_DISTANCES = wp.constant(EPISODE_LOG_KEYS.index("/episode/final_distance"))
LOG_OVERFLOWS = wp.constant(EPISODE_LOG_KEYS.index("/episode/contact_overflows"))
LOG_ITERATION_LIMITS = wp.constant(EPISODE_LOG_KEYS.index("/episode/iteration_limit_steps"))
LOG_DROP_AFTER_GRASP = wp.constant(EPISODE_LOG_KEYS.index("/episode/drop_after_grasp"))
LOG_TIMEOUT_GIVER_TOUCHING = wp.constant(EPISODE_LOG_KEYS.index("/episode/timeout_giver_touching"))
LOG_SLIPPED_SUCCESS = wp.constant(EPISODE_LOG_KEYS.index("/episode/slipped_success"))
LOG_RETURN = wp.constant(EPISODE_LOG_KEYS.index("/episode/return"))
LOG_TERMS = wp.constant(LOG_RETURN + 1)


@wp.func
def world_is_finite(body_q: wp.array[wp.transform], body_qd: wp.array[wp.spatial_vector],
                    joint_q: wp.array[float], w: int, params: TaskParams) -> bool:  # fmt: skip
    for b in range(w * params.bodies_per_world, (w + 1) * params.bodies_per_world):
        for k in range(7):
            if not wp.isfinite(body_q[b][k]):
                return False
        for k in range(6):
            if not wp.isfinite(body_qd[b][k]):
                return False
    for c in range(w * params.coords_per_world, (w + 1) * params.coords_per_world):
        if not wp.isfinite(joint_q[c]):
            return False
    return True


def window_steps(window: float, control_dt: float) -> int:
    """A speed's window [s] in whole control steps of ``control_dt`` [s], at least one."""
    return max(1, round(window / control_dt))


@wp.func
def object_in_giver_palm(body_q: wp.array[wp.transform], w: int, params: TaskParams) -> wp.vec3:
    """The object centre of world ``w`` in its giver palm frame [m]."""
    first = w * params.bodies_per_world
    palm, obj = body_q[first + params.giver_palm_body], body_q[first + params.object_body]
    return wp.transform_point(wp.transform_inverse(palm), wp.transform_get_translation(obj))


@wp.func
def track_giver_slip(body_q: wp.array[wp.transform], giver_object_force: wp.array[float], step: wp.int64, w: int,
                     params: TaskParams, slip_history: wp.array2d[wp.vec3], slipped: wp.array[wp.bool]):  # fmt: skip
    """The evaluation's interpenetration rule (handover.evaluation) while training: on step ``step`` of the
    episode, the object's displacement in the giver palm frame over the last ``W = slip_history.shape[0]`` steps,
    divided by their duration, above ``params.slip_speed`` while the giver touches it sets ``slipped``.
    ``slip_history[step % W, w]`` holds the position W steps ago (the reset state's for the first W steps)."""
    now = object_in_giver_palm(body_q, w, params)
    window = slip_history.shape[0]
    slot = int(step % wp.int64(window))
    speed = wp.length(now - slip_history[slot, w]) / (float(window) * params.control_dt)
    if giver_object_force[w] > params.giver_release_force and speed > params.slip_speed:
        slipped[w] = True
    slip_history[slot, w] = now


@wp.kernel
def reset_giver_slip(
    reset_mask: wp.array[wp.bool],
    body_q: wp.array[wp.transform],
    params: TaskParams,
    # outputs
    slip_history: wp.array2d[wp.vec3],
    slipped: wp.array[wp.bool],
):
    """Start :func:`track_giver_slip`'s window at the reset state of the worlds in ``reset_mask``."""
    w = wp.tid()
    if not reset_mask[w]:
        return
    now = object_in_giver_palm(body_q, w, params)
    for k in range(slip_history.shape[0]):
        slip_history[k, w] = now
    slipped[w] = False


@wp.kernel
def update_episode_end(
    body_q: wp.array[wp.transform],
    body_qd: wp.array[wp.spatial_vector],
    joint_q: wp.array[float],
    target_distance: wp.array[wp.vec3],
    grasp_now: wp.array[wp.bool],
    grasped: wp.array[wp.bool],
    giver_object_force: wp.array[float],
    receiver_ground_force: wp.array[float],
    params: TaskParams,
    # state, read and updated
    episode_length: wp.array[wp.int64],
    slip_history: wp.array2d[wp.vec3],
    slipped: wp.array[wp.bool],
    # outputs
    success: wp.array[wp.bool],
    outcome: wp.array[wp.int32],
):
    """Count the step, track the giver slip and set the outcome bits: TASK.md §9 endings, non-finite state, grasp
    held."""
    w = wp.tid()
    episode_length[w] = episode_length[w] + wp.int64(1)
    success[w] = False
    if not world_is_finite(body_q, body_qd, joint_q, w, params):
        outcome[w] = OUTCOME_NONFINITE
        return
    track_giver_slip(body_q, giver_object_force, episode_length[w], w, params, slip_history, slipped)
    first = w * params.bodies_per_world
    tool = body_q[first + params.tool_body]
    out = int(0)  # noqa: UP018, RUF046
    # The grasp of this very step counts (the reward kernel makes it sticky after this kernel).
    if grasped[w] or grasp_now[w]:
        out = out | OUTCOME_GRASPED
        reached = target_distance[w][1] < params.success_distance
        if reached and giver_object_force[w] <= params.giver_release_force:
            out = out | OUTCOME_SUCCESS
            success[w] = True
    if wp.transform_get_translation(body_q[first + params.object_body])[2] < params.drop_height:
        out = out | OUTCOME_DROP
    if wp.transform_get_translation(tool)[2] < params.tool_min_height:
        out = out | OUTCOME_TOOL_LOW
    if wp.length(wp.spatial_top(body_qd[first + params.tool_body])) > params.tool_max_speed:
        out = out | OUTCOME_TOOL_FAST
    if receiver_ground_force[w] > 0.0:
        out = out | OUTCOME_RECEIVER_GROUND
    # A knocked-away object cannot be handed over any more, and left running (the 0.25 g object can be
    # flung tens of metres) its position would swamp the observation normaliser's statistics.
    if target_distance[w][1] > params.object_max_distance:
        out = out | OUTCOME_OBJECT_LOST
    if episode_length[w] >= wp.int64(params.max_episode_length):
        out = out | OUTCOME_TIMEOUT
    outcome[w] = out


@wp.func
def log_value(log_sum: wp.array[float], log_count: wp.array[float], key: int, value: float):
    wp.atomic_add(log_sum, key, value)
    wp.atomic_add(log_count, key, 1.0)


@wp.kernel
def record_episode_end(
    outcome: wp.array[wp.int32],
    terms: wp.array2d[float],
    grasped: wp.array[wp.bool],
    hand_distance: wp.array[wp.vec3],
    target_distance: wp.array[wp.vec3],
    giver_object_force: wp.array[float],
    overflow_count: wp.array[wp.int32],
    iteration_limit_count: wp.array[wp.int32],
    params: TaskParams,
    slipped: wp.array[wp.bool],
    # state, read and updated
    reward: wp.array[float],
    episode_terms: wp.array2d[float],
    grasp_step: wp.array[wp.int32],
    episode_length: wp.array[wp.int64],
    # outputs
    dones: wp.array[wp.int64],
    time_outs: wp.array[wp.bool],
    reset_mask: wp.array[wp.bool],
    log_sum: wp.array[float],
    log_count: wp.array[float],
):
    """Sum the episode, and for worlds that end: dones, time-outs, statistics, reset mask."""
    w = wp.tid()
    out = outcome[w]
    finite = (out & OUTCOME_NONFINITE) == 0
    if finite:
        for t in range(terms.shape[1]):
            episode_terms[w, t] += terms[w, t]
        if grasped[w] and grasp_step[w] < 0:
            grasp_step[w] = int(episode_length[w])
    else:
        reward[w] = 0.0
    done = (out & ENDING) != 0
    time_out = (out & OUTCOME_TIMEOUT) != 0 and (out & TERMINAL) == 0
    if params.success_counts_as_timeout != 0 and (out & OUTCOME_SUCCESS) != 0:
        time_out = True
    dones[w] = wp.where(done, wp.int64(1), wp.int64(0))
    time_outs[w] = time_out
    reset_mask[w] = done
    if not done:
        return
    log_value(log_sum, log_count, LOG_FLAGS + 8, wp.where(finite, 0.0, 1.0))
    if finite:
        log_value(log_sum, log_count, LOG_FLAGS + 0, wp.where((out & OUTCOME_SUCCESS) != 0, 1.0, 0.0))
        log_value(log_sum, log_count, LOG_FLAGS + 1, wp.where(grasped[w], 1.0, 0.0))
        dropped = (out & OUTCOME_DROP) != 0
        log_value(log_sum, log_count, LOG_FLAGS + 2, wp.where(dropped, 1.0, 0.0))
        log_value(log_sum, log_count, LOG_DROP_AFTER_GRASP, wp.where(dropped and grasped[w], 1.0, 0.0))
        timed_out = (out & TERMINAL) == 0
        log_value(log_sum, log_count, LOG_FLAGS + 3, wp.where(timed_out, 1.0, 0.0))
        release_missing = (target_distance[w][1] < params.success_distance
                           and giver_object_force[w] > params.giver_release_force)  # fmt: skip
        log_value(log_sum, log_count, LOG_TIMEOUT_GIVER_TOUCHING,
                  wp.where(timed_out and grasped[w] and release_missing, 1.0, 0.0))  # fmt: skip
        log_value(log_sum, log_count, LOG_SLIPPED_SUCCESS,
                  wp.where((out & OUTCOME_SUCCESS) != 0 and slipped[w], 1.0, 0.0))  # fmt: skip
        log_value(log_sum, log_count, LOG_FLAGS + 4, wp.where((out & OUTCOME_TOOL_LOW) != 0, 1.0, 0.0))
        log_value(log_sum, log_count, LOG_FLAGS + 5, wp.where((out & OUTCOME_TOOL_FAST) != 0, 1.0, 0.0))
        log_value(log_sum, log_count, LOG_FLAGS + 6, wp.where((out & OUTCOME_RECEIVER_GROUND) != 0, 1.0, 0.0))
        log_value(log_sum, log_count, LOG_FLAGS + 7, wp.where((out & OUTCOME_OBJECT_LOST) != 0, 1.0, 0.0))
        log_value(log_sum, log_count, LOG_LENGTH, float(episode_length[w]) * params.control_dt)
        if grasp_step[w] >= 0:
            log_value(log_sum, log_count, LOG_TIME_TO_GRASP, float(grasp_step[w]) * params.control_dt)
        for k in range(3):
            log_value(log_sum, log_count, LOG_DISTANCES + k, hand_distance[w][k])
            log_value(log_sum, log_count, LOG_DISTANCES + 3 + k, target_distance[w][k])
        log_value(log_sum, log_count, LOG_OVERFLOWS, float(overflow_count[w]))
        log_value(log_sum, log_count, LOG_ITERATION_LIMITS, float(iteration_limit_count[w]))
        total = float(0.0)  # noqa: UP018
        for t in range(terms.shape[1]):
            total += episode_terms[w, t]
            log_value(log_sum, log_count, LOG_TERMS + t, episode_terms[w, t])
        log_value(log_sum, log_count, LOG_RETURN, total)
    for t in range(terms.shape[1]):
        episode_terms[w, t] = 0.0
    grasp_step[w] = -1
    episode_length[w] = wp.int64(0)


@wp.func
def first_above(cdf: wp.array[float], u: float) -> int:
    """The first index whose ``cdf`` (non-decreasing) exceeds ``u`` (the last one if none does: rounding)."""
    lo = int(0)  # noqa: RUF046, UP018  (Warp: a variable the loop reassigns is declared by its type)
    hi = cdf.shape[0] - 1
    while lo < hi:
        mid = (lo + hi) // 2
        if cdf[mid] > u:
            hi = mid
        else:
            lo = mid + 1
    return lo


@wp.kernel
def count_bank_endings(
    reset_mask: wp.array[wp.bool],
    outcome: wp.array[wp.int32],
    bank_index: wp.array[wp.int32],
    # state, read and updated
    bank_endings: wp.array2d[float],
):
    """Per bank entry, add each ending episode (``reset_mask``, before its reset) that started from it to column
    0 of ``bank_endings`` and, if it was not a §9 success, to column 1: ``failure_weighted``'s counts."""
    w = wp.tid()
    if not reset_mask[w]:
        return
    k = bank_index[w]
    wp.atomic_add(bank_endings, k, 0, 1.0)
    if (outcome[w] & OUTCOME_SUCCESS) == 0:
        wp.atomic_add(bank_endings, k, 1, 1.0)


@wp.kernel
def prepare_reset(
    reset_mask: wp.array[wp.bool],
    seed: int,
    home_q: wp.array[float],
    home_target_q: wp.array[float],
    bank_arm_q: wp.array2d[float],
    bank_object_q: wp.array2d[float],
    bank_offset: wp.array2d[float],
    bank_draw_order: wp.array[wp.int32],
    bank_draw_count: wp.array[wp.int32],
    bank_draw_cdf: wp.array[float],
    giver_arm_coords: wp.array[wp.int32],
    object_coords: wp.array[wp.int32],
    linear_speed: float,
    angular_speed: float,
    params: TaskParams,
    # state, read and updated
    episode_count: wp.array[wp.int32],
    # outputs
    reset_joint_q: wp.array[float],
    reset_target_q: wp.array[float],
    bank_index: wp.array[wp.int32],
    giver_offset: wp.array2d[float],
    giver_velocity: wp.array2d[float],
):
    """Draw a bank entry per resetting world (seeded by world and episode count) into the reset buffers.

    The draw is uniform over the first ``bank_draw_count[0]`` entries of ``bank_draw_order`` (the
    curriculum's share of the bank; all of it, in bank order, without a curriculum); with a non-empty
    ``bank_draw_cdf`` (the cumulative weights of the bank entries, ``failure_weighted``) entry k comes with
    probability ``(cdf[k] - cdf[k - 1]) / cdf[-1]`` instead."""
    w = wp.tid()
    if not reset_mask[w]:
        return
    # One random stream per (world, episode): draws never depend on other worlds or on timing.
    state = wp.rand_init(seed, w + reset_mask.shape[0] * episode_count[w])
    episode_count[w] = episode_count[w] + 1
    k = int(0)  # noqa: RUF046, UP018  (Warp: a variable the branches reassign is declared by its type)
    if bank_draw_cdf.shape[0] == 0:
        k = bank_draw_order[int(wp.randu(state) % wp.uint32(bank_draw_count[0]))]
    else:
        k = first_above(bank_draw_cdf, wp.randf(state) * bank_draw_cdf[bank_draw_cdf.shape[0] - 1])
    bank_index[w] = k
    base = w * params.coords_per_world
    for c in range(params.coords_per_world):
        reset_joint_q[base + c] = home_q[c]
        reset_target_q[base + c] = home_target_q[c]
    for j in range(giver_arm_coords.shape[0]):
        reset_joint_q[base + giver_arm_coords[j]] = bank_arm_q[k, j]
        reset_target_q[base + giver_arm_coords[j]] = bank_arm_q[k, j]
    for c in range(7):
        reset_joint_q[base + object_coords[c]] = bank_object_q[k, c]
        reset_target_q[base + object_coords[c]] = bank_object_q[k, c]
    v = wp.sample_unit_sphere_surface(state) * linear_speed
    omega = wp.sample_unit_sphere_surface(state) * angular_speed
    for c in range(3):
        giver_offset[w, c] = bank_offset[k, c]
        giver_offset[w, 3 + c] = bank_offset[k, 3 + c]
        giver_velocity[w, c] = v[c]
        giver_velocity[w, 3 + c] = omega[c]


@wp.func
def euler_rate_matrix(e: wp.vec3) -> wp.mat33:
    """E with omega = E d(e)/dt for R = Rz(e.z) Ry(e.y) Rx(e.x), omega in the world frame."""
    cy = wp.cos(e[1])
    sy = wp.sin(e[1])
    cz = wp.cos(e[2])
    sz = wp.sin(e[2])
    return wp.mat33(cz * cy, -sz, 0.0, sz * cy, cz, 0.0, -sy, 0.0, 1.0)


@wp.kernel
def move_giver_target(
    nominal: wp.transform,
    position_range: wp.vec3,
    rotation_range: wp.vec3,
    angular_speed: float,
    dt: float,
    # state, read and updated
    giver_offset: wp.array2d[float],
    giver_velocity: wp.array2d[float],
    # outputs
    giver_target: wp.array[wp.transform],
):
    """Advance the giver palm target at constant speeds, turning back at the faces of the reset box.

    Position offsets: a velocity component whose step would leave the box is reversed first. The
    orientation is R_xyz(e) R_nominal; omega (world frame, |omega| = angular_speed) moves e at
    E(e)^-1 omega; a component of that rate that would leave its range is reversed and omega
    rescaled to angular_speed. Every step thus moves at exactly both speeds and stays in the box.
    """
    w = wp.tid()
    p = wp.vec3(giver_offset[w, 0], giver_offset[w, 1], giver_offset[w, 2])
    e = wp.vec3(giver_offset[w, 3], giver_offset[w, 4], giver_offset[w, 5])
    v = wp.vec3(giver_velocity[w, 0], giver_velocity[w, 1], giver_velocity[w, 2])
    omega = wp.vec3(giver_velocity[w, 3], giver_velocity[w, 4], giver_velocity[w, 5])
    rate_of_e = wp.inverse(euler_rate_matrix(e))
    e_rate = rate_of_e * omega
    turned = bool(False)  # noqa: UP018
    for k in range(3):
        if wp.abs(p[k] + v[k] * dt) > position_range[k]:
            v[k] = -v[k]
        if wp.abs(e[k] + e_rate[k] * dt) > rotation_range[k]:
            e_rate[k] = -e_rate[k]
            turned = True
    if turned:
        omega = wp.normalize(euler_rate_matrix(e) * e_rate) * angular_speed
        e_rate = rate_of_e * omega
    p = p + v * dt
    e = e + e_rate * dt
    for k in range(3):  # only float rounding can be left outside
        p[k] = wp.clamp(p[k], -position_range[k], position_range[k])
        e[k] = wp.clamp(e[k], -rotation_range[k], rotation_range[k])
    for k in range(3):
        giver_offset[w, k] = p[k]
        giver_offset[w, 3 + k] = e[k]
        giver_velocity[w, k] = v[k]
        giver_velocity[w, 3 + k] = omega[k]
    giver_target[w] = wp.transform(
        wp.transform_get_translation(nominal) + p, quat_from_euler_xyz(e) * wp.transform_get_rotation(nominal)
    )


def launch_update_episode_end(*, scene, target_distance, grasp_now, grasped, params, episode, success,
                              outcome) -> None:  # fmt: skip
    """Launch :func:`update_episode_end` on the state and contact sums of a ``HandoverScene``; ``episode``: the
    ``EpisodeState`` (its length and slip are updated)."""
    wp.launch(
        update_episode_end,
        dim=outcome.shape[0],
        inputs=[scene.state.body_q, scene.state.body_qd, scene.state.joint_q, target_distance, grasp_now, grasped,
                scene.giver_object_force, scene.receiver_ground_force, params, episode.length, episode.slip_history,
                episode.slipped],
        outputs=[success, outcome],
        device=outcome.device,
    )


def launch_record_episode_end(*, outcome, terms, grasped, hand_distance, target_distance, giver_object_force,
                              overflow_count, iteration_limit_count, params, reward, episode, dones, time_outs,
                              reset_mask, log_sum, log_count) -> None:  # fmt: skip
    """Launch :func:`record_episode_end`; ``episode`` holds the per-world episode sums (``EpisodeState``)."""
    wp.launch(
        record_episode_end,
        dim=outcome.shape[0],
        inputs=[outcome, terms, grasped, hand_distance, target_distance, giver_object_force, overflow_count,
                iteration_limit_count, params, episode.slipped, reward, episode.terms, episode.grasp_step,
                episode.length],
        outputs=[dones, time_outs, reset_mask, log_sum, log_count],
        device=outcome.device,
    )


def launch_reset_giver_slip(*, reset_mask, body_q, params, episode) -> None:
    """Launch :func:`reset_giver_slip` on the ``EpisodeState``'s slip, after the scene's reset."""
    wp.launch(reset_giver_slip, dim=reset_mask.shape[0], inputs=[reset_mask, body_q, params],
              outputs=[episode.slip_history, episode.slipped], device=reset_mask.device)  # fmt: skip


def launch_count_bank_endings(*, reset_mask, outcome, bank_index, bank_endings) -> None:
    wp.launch(count_bank_endings, dim=reset_mask.shape[0], inputs=[reset_mask, outcome, bank_index],
              outputs=[bank_endings], device=reset_mask.device)  # fmt: skip


def launch_prepare_reset(*, reset_mask, seed, home_q, home_target_q, bank, bank_draw_order, bank_draw_count,
                         bank_draw_cdf, giver_arm_coords, object_coords, linear_speed, angular_speed, params, episode,
                         reset_joint_q, reset_target_q, giver) -> None:  # fmt: skip
    """Launch :func:`prepare_reset`: bank draws into the scene's reset buffers and the giver motion state."""
    wp.launch(
        prepare_reset,
        dim=reset_mask.shape[0],
        inputs=[reset_mask, seed, home_q, home_target_q, bank.arm_q, bank.object_q, bank.offset, bank_draw_order,
                bank_draw_count, bank_draw_cdf, giver_arm_coords, object_coords, linear_speed, angular_speed, params,
                episode.count],
        outputs=[reset_joint_q, reset_target_q, episode.bank_index, giver.offset, giver.velocity],
        device=reset_mask.device,
    )


def launch_move_giver_target(*, nominal, position_range, rotation_range, angular_speed, dt, giver) -> None:
    """Launch :func:`move_giver_target` on the giver motion state (``GiverMotion``)."""
    wp.launch(
        move_giver_target,
        dim=giver.target.shape[0],
        inputs=[nominal, position_range, rotation_range, angular_speed, dt, giver.offset, giver.velocity],
        outputs=[giver.target],
        device=giver.target.device,
    )
