"""Warp kernels of the handover step: actions to targets, task frames, observations.

One thread per world; no host synchronisation, so they sit inside the captured step. The task
layer calls the ``launch_*`` wrappers only. Frames and observations are in the receiver base frame;
Warp quaternions are (x, y, z, w), observations (w, x, y, z) with w >= 0, converted in
:func:`quat_to_obs` only (docs/conventions.md).
"""

from __future__ import annotations

import warp as wp

vec9 = wp.types.vector(length=9, dtype=wp.float32)


@wp.struct
class TaskParams:
    """Scalars and per-world strides of the task kernels (passed by value: re-capture after a change)."""

    bodies_per_world: wp.int32
    coords_per_world: wp.int32
    tool_body: wp.int32
    """Receiver palm body (the tool frame), index within a world."""
    base_body: wp.int32
    """Receiver base body (the observation frame), index within a world."""
    object_body: wp.int32
    giver_palm_body: wp.int32
    action_gain: wp.float32
    translation_step: wp.float32
    """[m] per unit action."""
    rotation_step: wp.float32
    """[rad] per unit action."""
    obs_rounding: wp.float32
    """[rad]; 0 disables rounding of the synergy joints."""
    max_episode_length: wp.int32
    drop_height: wp.float32
    tool_min_height: wp.float32
    tool_max_speed: wp.float32
    object_max_distance: wp.float32
    """[m] grasp frame to target beyond which the object is lost."""
    success_distance: wp.float32
    giver_release_force: wp.float32
    slip_speed: wp.float32
    """[m/s] the object faster than this in the giver palm frame, while the giver touches it, slipped."""
    giver_release_speed: wp.float32
    """[rad/s] giver hand joint targets move to open at most this fast once grasped (inf: at once)."""
    success_counts_as_timeout: wp.int32
    control_dt: wp.float32
    """[s] policy step."""
    grasp_symmetry: wp.int32
    """Turns of the grasp frame the hand frame may take it by, per revolution about ``grasp_symmetry_axis``: 1
    none (the paper), n every n-th of a turn, 0 any turn (``nearest_symmetric_grasp``)."""
    grasp_symmetry_axis: wp.vec3
    """The object's long axis in the grasp frame (unit)."""


@wp.struct
class ObservationNoise:
    """Standard deviations of the Gaussian noise on the policy observations (all 0: exact values)."""

    tool_position: wp.float32
    """[m] per base-frame axis."""
    tool_rotation: wp.float32
    """[rad] per component of the rotation vector of a small rotation, applied in the base frame."""
    object_position: wp.float32
    """[m] on the grasp frame."""
    object_rotation: wp.float32
    """[rad] on the grasp frame."""
    synergy: wp.float32
    """[rad] on each synergy mean."""
    seed: wp.int32
    """Seeds the noise streams (one per world, episode and step)."""


@wp.func
def quat_to_obs(q: wp.quat) -> wp.vec4:
    """The one conversion of Warp (x, y, z, w) to the observations' (w, x, y, z) with w >= 0."""
    s = 1.0
    if q[3] < 0.0:
        s = -1.0
    return wp.vec4(s * q[3], s * q[0], s * q[1], s * q[2])


@wp.func
def quat_from_euler_xyz(e: wp.vec3) -> wp.quat:
    """R = Rz(e.z) Ry(e.y) Rx(e.x) (extrinsic XYZ, as in docs/conventions.md)."""
    qx = wp.quat_from_axis_angle(wp.vec3(1.0, 0.0, 0.0), e[0])
    qy = wp.quat_from_axis_angle(wp.vec3(0.0, 1.0, 0.0), e[1])
    qz = wp.quat_from_axis_angle(wp.vec3(0.0, 0.0, 1.0), e[2])
    return qz * qy * qx


@wp.kernel
def apply_actions(
    actions: wp.array2d[float],
    body_q: wp.array[wp.transform],
    joint_q: wp.array[float],
    hand_coords: wp.array[wp.int32],
    synergy_gain: wp.array2d[float],
    hand_fixed: wp.array[wp.bool],
    hand_fixed_q: wp.array[float],
    hand_lower: wp.array[float],
    hand_upper: wp.array[float],
    giver_hand_coords: wp.array[wp.int32],
    giver_open_q: wp.array[float],
    grasped: wp.array[wp.bool],
    params: TaskParams,
    # outputs
    tool_target: wp.array[wp.transform],
    joint_target_q: wp.array[float],
    bad_action_count: wp.array[wp.int32],
):
    """Tool target from the 6 arm actions, receiver hand targets from the 3 synergies; once grasped, the
    giver hand targets move towards open at ``params.giver_release_speed``.

    A world whose action has a non-finite entry acts as if it were zero and is counted in
    ``bad_action_count``; the host raises on it at its next read.
    """
    w = wp.tid()
    finite = bool(True)  # noqa: UP018
    for k in range(actions.shape[1]):
        if not wp.isfinite(actions[w, k]):
            finite = False
    a = vec9()
    if finite:
        for k in range(9):
            a[k] = wp.clamp(actions[w, k] * params.action_gain, -1.0, 1.0)
    else:
        wp.atomic_add(bad_action_count, w, 1)

    tool = body_q[w * params.bodies_per_world + params.tool_body]
    step = wp.transform(
        wp.vec3(a[0], a[1], a[2]) * params.translation_step,
        quat_from_euler_xyz(wp.vec3(a[3], a[4], a[5]) * params.rotation_step),
    )
    tool_target[w] = tool * step  # increments in the tool frame

    base = w * params.coords_per_world
    for j in range(hand_coords.shape[0]):
        i = base + hand_coords[j]
        target = hand_fixed_q[j]
        if not hand_fixed[j]:
            target = joint_q[i]  # increments on the measured angles (TASK.md §5)
            for s in range(3):
                target += synergy_gain[s, j] * a[6 + s]
        joint_target_q[i] = wp.clamp(target, hand_lower[j], hand_upper[j])
    if grasped[w]:
        max_change = params.giver_release_speed * params.control_dt
        for j in range(giver_hand_coords.shape[0]):
            i = base + giver_hand_coords[j]
            target = giver_open_q[j]
            change = target - joint_target_q[i]
            if wp.abs(change) > max_change:
                target = joint_target_q[i] + wp.sign(change) * max_change
            joint_target_q[i] = target


@wp.func
def mean_position(body_q: wp.array[wp.transform], first: int, bodies: wp.array[wp.int32]) -> wp.vec3:
    p = wp.vec3(0.0)
    for k in range(bodies.shape[0]):
        p += wp.transform_get_translation(body_q[first + bodies[k]])
    return p / float(bodies.shape[0])


@wp.func
def nearest_symmetric_grasp(grasp: wp.transform, hand: wp.transform, symmetry: int, axis: wp.vec3) -> wp.transform:
    """``grasp`` turned about its ``axis`` (unit, grasp frame) by the turn, a multiple of 2π/``symmetry`` (any
    angle for 0), that brings its orientation nearest ``hand``'s: the twist of the hand in the grasp frame about
    ``axis`` (swing-twist decomposition), rounded to the symmetry. Both quaternion signs give the same frame."""
    q = wp.transform_get_rotation(grasp)
    relative = wp.quat_inverse(q) * wp.transform_get_rotation(hand)
    along = relative[0] * axis[0] + relative[1] * axis[1] + relative[2] * axis[2]
    angle = 2.0 * wp.atan2(along, relative[3])
    if symmetry > 0:
        step = 2.0 * wp.pi / float(symmetry)
        angle = wp.round(angle / step) * step
    return wp.transform(wp.transform_get_translation(grasp), q * wp.quat_from_axis_angle(axis, angle))


@wp.kernel
def compute_task_frames(
    body_q: wp.array[wp.transform],
    receiver_knuckles: wp.array[wp.int32],
    giver_knuckles: wp.array[wp.int32],
    hand_frame_offset: wp.vec3,
    grasp_in_object: wp.transform,
    params: TaskParams,
    # outputs
    tool_pose: wp.array[wp.transform],
    hand_pose: wp.array[wp.transform],
    back_pose: wp.array[wp.transform],
    grasp_pose: wp.array[wp.transform],
    giver_pose: wp.array[wp.transform],
    robots_distance: wp.array[float],
    object_distance: wp.array[float],
):
    """Tool, hand, back, grasp and giver palm frames in the receiver base frame; m_MAN distances [m].

    Back frame: mean of the receiver's finger-base links, tool orientation. Hand frame: back frame
    moved by ``hand_frame_offset`` in the tool frame. Grasp frame: object pose times ``grasp_in_object``,
    turned by the object's symmetry to the hand frame's nearest (``params.grasp_symmetry``; 1: as it is).
    d_ROBOTS / d_OBJ: receiver knuckle mean to giver knuckle mean / to the object centre.
    """
    w = wp.tid()
    first = w * params.bodies_per_world
    to_base = wp.transform_inverse(body_q[first + params.base_body])
    tool = body_q[first + params.tool_body]
    obj = body_q[first + params.object_body]
    knuckles = mean_position(body_q, first, receiver_knuckles)
    back = wp.transform(knuckles, wp.transform_get_rotation(tool))
    hand = wp.transform(wp.transform_point(back, hand_frame_offset), wp.transform_get_rotation(tool))
    tool_pose[w] = to_base * tool
    back_pose[w] = to_base * back
    hand_pose[w] = to_base * hand
    grasp = to_base * obj * grasp_in_object
    if params.grasp_symmetry != 1:
        grasp = nearest_symmetric_grasp(grasp, hand_pose[w], params.grasp_symmetry, params.grasp_symmetry_axis)
    grasp_pose[w] = grasp
    giver_pose[w] = to_base * body_q[first + params.giver_palm_body]
    robots_distance[w] = wp.length(knuckles - mean_position(body_q, first, giver_knuckles))
    object_distance[w] = wp.length(knuckles - wp.transform_get_translation(obj))


@wp.func
def write_pose(obs: wp.array2d[float], w: int, col: int, pose: wp.transform) -> int:
    """Position then (w, x, y, z) quaternion from column ``col``; returns the next column."""
    p = wp.transform_get_translation(pose)
    q = quat_to_obs(wp.transform_get_rotation(pose))
    for k in range(3):
        obs[w, col + k] = p[k]
    for k in range(4):
        obs[w, col + 3 + k] = q[k]
    return col + 7


@wp.func
def perturb_pose(pose: wp.transform, translation: wp.vec3, rotation_vector: wp.vec3) -> wp.transform:
    """``pose`` moved by ``translation`` and rotated by exp(``rotation_vector``), both in the pose's parent frame."""
    q = wp.transform_get_rotation(pose)
    angle = wp.length(rotation_vector)
    if angle > 0.0:  # zero noise leaves the quaternion bit-identical
        q = wp.normalize(wp.quat_from_axis_angle(rotation_vector / angle, angle) * q)
    return wp.transform(wp.transform_get_translation(pose) + translation, q)


@wp.func
def noise_stream(noise: ObservationNoise, params: TaskParams, episode_count: wp.int32, episode_length: wp.int64,
                 stream: int) -> wp.uint32:  # fmt: skip
    """Random state of one world's noise at one (episode, step): the same seed gives the same noise whatever
    the timing. ``stream`` keeps apart the draws of one world's observation groups."""
    step = (episode_count * (params.max_episode_length + 1)) + int(episode_length)
    return wp.rand_init(noise.seed + step, stream)


@wp.kernel
def compute_policy_observations(
    tool_pose: wp.array[wp.transform],
    grasp_pose: wp.array[wp.transform],
    joint_q: wp.array[float],
    hand_coords: wp.array[wp.int32],
    synergy_mean: wp.array2d[float],
    episode_count: wp.array[wp.int32],
    episode_length: wp.array[wp.int64],
    params: TaskParams,
    noise: ObservationNoise,
    # outputs
    obs: wp.array2d[float],
):
    """The paper's 17 values: tool pose, grasp frame pose (base frame), three synergy means [rad],
    each with its configured Gaussian noise."""
    w = wp.tid()
    state = noise_stream(noise, params, episode_count[w], episode_length[w], w)
    tool = perturb_pose(
        tool_pose[w],
        noise.tool_position * wp.vec3(wp.randn(state), wp.randn(state), wp.randn(state)),
        noise.tool_rotation * wp.vec3(wp.randn(state), wp.randn(state), wp.randn(state)),
    )
    grasp = perturb_pose(
        grasp_pose[w],
        noise.object_position * wp.vec3(wp.randn(state), wp.randn(state), wp.randn(state)),
        noise.object_rotation * wp.vec3(wp.randn(state), wp.randn(state), wp.randn(state)),
    )
    col = write_pose(obs, w, 0, tool)
    col = write_pose(obs, w, col, grasp)
    for s in range(3):
        m = float(0.0)  # noqa: UP018
        for j in range(hand_coords.shape[0]):
            q = joint_q[w * params.coords_per_world + hand_coords[j]]
            if params.obs_rounding > 0.0:
                q = wp.round(q / params.obs_rounding) * params.obs_rounding
            m += synergy_mean[s, j] * q
        obs[w, col + s] = m + noise.synergy * wp.randn(state)


@wp.kernel
def compute_giver_observations(
    giver_pose: wp.array[wp.transform],
    giver_object_force: wp.array[float],
    reset_mask: wp.array[wp.bool],
    episode_count: wp.array[wp.int32],
    episode_length: wp.array[wp.int64],
    params: TaskParams,
    noise: ObservationNoise,
    # outputs
    obs: wp.array2d[float],
):
    """What the giver robot knows of itself (beyond the paper): its palm pose (base frame, with the tool's
    encoder noise) and 1 while its hand still touches the object (force above ``giver_release_force``, what
    keeps §9's success from coming; 0 on a reset step, whose force was the ended episode's)."""
    w = wp.tid()
    # Streams past the world count: apart from the policy group's draws of the same step.
    state = noise_stream(noise, params, episode_count[w], episode_length[w], obs.shape[0] + w)
    palm = perturb_pose(
        giver_pose[w],
        noise.tool_position * wp.vec3(wp.randn(state), wp.randn(state), wp.randn(state)),
        noise.tool_rotation * wp.vec3(wp.randn(state), wp.randn(state), wp.randn(state)),
    )
    col = write_pose(obs, w, 0, palm)
    obs[w, col] = wp.where(giver_object_force[w] > params.giver_release_force and not reset_mask[w], 1.0, 0.0)


GIVER_OBS_DIM = 8
"""Columns of the ``giver`` group: palm position, quaternion (w, x, y, z), touching flag."""


@wp.func
def write_touch(
    obs: wp.array2d[float],
    w: int,
    col: int,
    joint_q: wp.array[float],
    hand_coords: wp.array[wp.int32],
    contact: wp.array2d[wp.bool],
    reset_mask: wp.array[wp.bool],
    params: TaskParams,
) -> int:
    """The hand's joint angles [rad], then 1 per touching contact sensor (0 on a reset step, whose contacts were
    the ended episode's), from column ``col``; returns the next column."""
    for j in range(hand_coords.shape[0]):
        obs[w, col + j] = joint_q[w * params.coords_per_world + hand_coords[j]]
    col += hand_coords.shape[0]
    for s in range(contact.shape[1]):
        obs[w, col + s] = wp.where(contact[w, s] and not reset_mask[w], 1.0, 0.0)
    return col + contact.shape[1]


@wp.kernel
def compute_touch_observations(
    joint_q: wp.array[float],
    hand_coords: wp.array[wp.int32],
    contact: wp.array2d[wp.bool],
    reset_mask: wp.array[wp.bool],
    params: TaskParams,
    # outputs
    obs: wp.array2d[float],
):
    """What the receiver hand feels of its grip (beyond the paper): its 16 joint angles, unrounded, and its
    contact sensors, the values the critic group holds in its columns for them."""
    w = wp.tid()
    write_touch(obs, w, 0, joint_q, hand_coords, contact, reset_mask, params)


@wp.kernel
def compute_critic_observations(
    body_q: wp.array[wp.transform],
    body_qd: wp.array[wp.spatial_vector],
    joint_q: wp.array[float],
    hand_coords: wp.array[wp.int32],
    giver_pose: wp.array[wp.transform],
    contact: wp.array2d[wp.bool],
    reset_mask: wp.array[wp.bool],
    phase: wp.array[wp.int32],
    grasped: wp.array[wp.bool],
    hand_distance: wp.array[wp.vec3],
    target_distance: wp.array[wp.vec3],
    episode_length: wp.array[wp.int64],
    params: TaskParams,
    # outputs
    obs: wp.array2d[float],
):
    """Privileged values (base frame): tool and object velocities, giver palm pose, hand joints,
    contacts (cleared on a reset step), phase one-hot, grasp flag, distances, episode progress."""
    w = wp.tid()
    first = w * params.bodies_per_world
    rot = wp.quat_inverse(wp.transform_get_rotation(body_q[first + params.base_body]))
    col = int(0)  # noqa: UP018, RUF046
    for b in range(2):
        body = params.tool_body
        if b == 1:
            body = params.object_body
        v = body_qd[first + body]
        lin = wp.quat_rotate(rot, wp.spatial_top(v))
        ang = wp.quat_rotate(rot, wp.spatial_bottom(v))
        for k in range(3):
            obs[w, col + k] = lin[k]
            obs[w, col + 3 + k] = ang[k]
        col += 6
    col = write_pose(obs, w, col, giver_pose[w])
    col = write_touch(obs, w, col, joint_q, hand_coords, contact, reset_mask, params)
    for p in range(4):
        obs[w, col + p] = wp.where(phase[w] == p, 1.0, 0.0)
    col += 4
    obs[w, col] = wp.where(grasped[w], 1.0, 0.0)
    for k in range(3):
        obs[w, col + 1 + k] = hand_distance[w][k]
        obs[w, col + 4 + k] = target_distance[w][k]
    obs[w, col + 7] = float(episode_length[w]) / float(params.max_episode_length)


CRITIC_FIXED_COLUMNS = 6 + 6 + 7 + 4 + 1 + 3 + 3 + 1
"""Critic columns besides the hand joints and the contact sensors."""


def launch_apply_actions(*, actions, body_q, joint_q, hand, giver_hand_coords, giver_open_q, grasped, params,
                         tool_target, joint_target_q, bad_action_count) -> None:  # fmt: skip
    """Launch :func:`apply_actions`; ``hand`` holds the receiver hand tables (see ``HandTables``)."""
    wp.launch(
        apply_actions,
        dim=actions.shape[0],
        inputs=[actions, body_q, joint_q, hand.coords, hand.synergy_gain, hand.fixed, hand.fixed_q, hand.lower,
                hand.upper, giver_hand_coords, giver_open_q, grasped, params],
        outputs=[tool_target, joint_target_q, bad_action_count],
        device=actions.device,
    )


def launch_compute_task_frames(*, body_q, receiver_knuckles, giver_knuckles, hand_frame_offset, grasp_in_object,
                               params, frames) -> None:  # fmt: skip
    """Launch :func:`compute_task_frames` into ``frames`` (a ``TaskFrames``)."""
    wp.launch(
        compute_task_frames,
        dim=frames.tool.shape[0],
        inputs=[body_q, receiver_knuckles, giver_knuckles, hand_frame_offset, grasp_in_object, params],
        outputs=[frames.tool, frames.hand, frames.back, frames.grasp, frames.giver, frames.robots_distance,
                 frames.object_distance],
        device=body_q.device,
    )


def launch_compute_policy_observations(*, frames, joint_q, hand, episode, params, noise, obs) -> None:
    """Launch :func:`compute_policy_observations`, obs shape (world_count, 17); ``episode``: an ``EpisodeState``."""
    wp.launch(
        compute_policy_observations,
        dim=obs.shape[0],
        inputs=[frames.tool, frames.grasp, joint_q, hand.coords, hand.synergy_mean, episode.count, episode.length,
                params, noise],
        outputs=[obs],
        device=obs.device,
    )


def launch_compute_giver_observations(*, frames, giver_object_force, reset_mask, episode, params, noise,
                                      obs) -> None:  # fmt: skip
    """Launch :func:`compute_giver_observations`, obs shape (world_count, GIVER_OBS_DIM)."""
    wp.launch(
        compute_giver_observations,
        dim=obs.shape[0],
        inputs=[frames.giver, giver_object_force, reset_mask, episode.count, episode.length, params, noise],
        outputs=[obs],
        device=obs.device,
    )


def launch_compute_touch_observations(*, joint_q, hand, contact, reset_mask, params, obs) -> None:
    """Launch :func:`compute_touch_observations`, obs shape (world_count, 16 + S)."""
    wp.launch(
        compute_touch_observations,
        dim=obs.shape[0],
        inputs=[joint_q, hand.coords, contact, reset_mask, params],
        outputs=[obs],
        device=obs.device,
    )


def launch_compute_critic_observations(*, body_q, body_qd, joint_q, hand, frames, contact, reset_mask, phase,
                                       grasped, hand_distance, target_distance, episode_length, params,
                                       obs) -> None:  # fmt: skip
    """Launch :func:`compute_critic_observations`, obs shape (world_count, CRITIC_FIXED_COLUMNS + 16 + S)."""
    wp.launch(
        compute_critic_observations,
        dim=obs.shape[0],
        inputs=[body_q, body_qd, joint_q, hand.coords, frames.giver, contact, reset_mask, phase, grasped,
                hand_distance, target_distance, episode_length, params],
        outputs=[obs],
        device=obs.device,
    )
