"""The handover task as an RSL-RL 6.1 ``VecEnv``: receiver actions, reward, episode end, resets.

One :meth:`HandoverEnv.step` is one device program: actions to joint targets (tool IK, synergies,
giver hand, moving giver), the physics substeps, frames, contacts, reward, episode end, statistics,
the masked reset of ended worlds and the observations. With ``sim.use_graph`` it is captured once
as a single (CUDA) graph and replayed; torch only copies the actions in and the outputs out, and the
host reads the episode statistics every ``task.log_interval`` steps. Details: docs/task.md.
"""

from __future__ import annotations

import logging
import math

import newton
import numpy as np
import torch
import warp as wp
from rsl_rl.env import VecEnv
from tensordict import TensorDict

from handover.assets import FINGER_BASE_LINKS, HAND_JOINTS, OBJECTS, SENSOR_LINKS, object_length
from handover.kernels import (
    REWARD_TERM_NAMES,
    contact_layout,
    create_reward_state,
    distance_params_from_config,
    launch_aggregate_contacts,
    launch_apply_dls_step,
    launch_compute_arm_jacobian,
    launch_compute_handover_reward,
    launch_compute_reward_distances,
    launch_reset_reward_state,
    reward_params_from_config,
)
from handover.kernels import episode as ek
from handover.kernels import task_frames as fk
from handover.sim.scene import HandoverScene, RobotLayout
from handover.task.buffers import EpisodeState, GiverMotion, HandTables, TaskFrames
from handover.task.config import EnvConfig
from handover.task.giver_poses import build_giver_pose_bank

log = logging.getLogger(__name__)

ACTION_DIM = 9
POLICY_OBS_DIM = 17
OBS_GROUPS = ("policy", "critic", "touch", "giver", "object")
"""The observation groups, in the order ``get_observations`` returns those the config asks for."""
SUCCESS_KEY = "/episode/success"
"""The ``extras["log"]`` key of the success rate of ended episodes (the curriculum's signal)."""
SENSOR_CLASSES = tuple(
    "palm" if link == "palm" else "thumb" if link.startswith("th") else
    {"proximal": "proximal", "medial": "medial", "distal": "fingertip", "tip": "fingertip"}.get(link[3:], "other")
    for link in SENSOR_LINKS
)  # fmt: skip
"""Contact-weight class of each receiver sensor link (TASK.md §6): finger bases are ``other``."""


def object_features(name: str) -> tuple[float, float, float]:
    """The ``object`` observation group of object ``name``: shape (1.0 cylinder, 0.0 box), length and width [m]."""
    spec = OBJECTS[name]
    cylinder = spec["shape"] == "cylinder"
    width = 2.0 * spec["radius"] if cylinder else spec["size"][0]
    return float(cylinder), object_length(name), width


class HandoverEnv(VecEnv):
    """N worlds of the handover task on one Warp device; see the module docstring."""

    def __init__(self, cfg: EnvConfig):
        self.cfg = cfg
        self.scene = scene = HandoverScene(cfg.sim, cfg.scene, cfg.object)
        n = self.num_envs = scene.num_envs
        self.num_actions = ACTION_DIM
        self.max_episode_length = cfg.task.episode_length
        self.device = str(wp.device_to_torch(scene.device))
        dev = scene.device
        self.bank = build_giver_pose_bank(scene, cfg.task, cfg.seed)
        self._params = self._task_params()
        self._noise = self._observation_noise()
        # Resets draw from the first _bank_draw_count entries of _bank_draw_order (the curriculum).
        entries = self.bank.arm_q.shape[0]
        if cfg.curriculum.name == "none":
            order = np.arange(entries)
        else:
            order = np.argsort(self.bank.box_distance, kind="stable")
        self._bank_draw_order = wp.array(order.astype(np.int32), device=dev)
        self._bank_draw_count = wp.zeros(1, dtype=wp.int32, device=dev)
        self._set_curriculum_level(cfg.curriculum.start_level)
        # failure_weighted: the draw's cumulative weights over the bank (empty: the uniform draw above) and
        # each entry's decayed counts of the episodes that started from it and of their failures
        self._bank_draw_cdf = wp.zeros(0, dtype=float, device=dev)
        self._bank_endings = None
        if cfg.curriculum.name == "failure_weighted":
            self._bank_draw_cdf = wp.zeros(entries, dtype=float, device=dev)
            self._bank_endings = wp.zeros((entries, 2), dtype=float, device=dev)
            self._draw_by_failures(np.zeros((entries, 2)))
        self._hand = HandTables.build(scene, cfg.task)
        self._receiver_arm = self._arm_tables(scene.receiver, cfg.task.ik_damping)
        self._giver_arm = self._arm_tables(scene.giver, cfg.perturbation.ik_damping)
        self._knuckles = {r: wp.array([layout.link_bodies[k] for k in FINGER_BASE_LINKS], dtype=wp.int32, device=dev)
                          for r, layout in (("receiver", scene.receiver), ("giver", scene.giver))}  # fmt: skip
        home_q = scene.home_joint_q()
        self._home_q = wp.array(home_q.astype(np.float32), device=dev)
        self._home_target_q = wp.array(scene.home_target_q(home_q).astype(np.float32), device=dev)
        open_q = [cfg.scene.receiver_hand_open_q.get(name, 0.0) for name in HAND_JOINTS]
        limits = (scene.model.joint_limit_lower, scene.model.joint_limit_upper)
        lo, hi = (a.numpy()[scene.giver.hand_dofs] for a in limits)
        self._giver_open_q = wp.array(np.clip(open_q, lo, hi).astype(np.float32), device=dev)
        self._giver_hand_coords = wp.array(scene.giver.hand_coords.astype(np.int32), device=dev)
        self._giver_arm_coords = wp.array(scene.giver.arm_coords.astype(np.int32), device=dev)
        self._object_coords = wp.array(scene.object_coords.astype(np.int32), device=dev)
        self._grasp_in_object = wp.transform(wp.vec3(0.0, 0.0, cfg.object.grasp_offset),
                                             wp.normalize(wp.quat(*cfg.task.grasp_frame_quat)))  # fmt: skip
        self._hand_frame_offset = wp.vec3(*cfg.task.hand_frame_offset)

        self._distance_params = distance_params_from_config(cfg.reward)
        self._reward_params = reward_params_from_config(cfg.reward)
        units, thumb = contact_layout(cfg.reward, SENSOR_CLASSES)
        self._contact_units = wp.array(units, device=dev)
        self._contact_thumb = wp.array(thumb, dtype=wp.bool, device=dev)
        s = len(SENSOR_LINKS)
        self._contact = wp.zeros((n, s), dtype=wp.bool, device=dev)
        self._contact_sums = [wp.zeros(n, dtype=t, device=dev) for t in (wp.float32, wp.int32, wp.float32, wp.float32)]
        self._grasp_now = wp.zeros(n, dtype=wp.bool, device=dev)
        self._reward_state = create_reward_state(n, dev)
        self._frames = TaskFrames.allocate(n, dev)
        slip_window_steps = ek.window_steps(cfg.task.slip_window, cfg.sim.control_dt)
        self._episode = EpisodeState.allocate(n, len(REWARD_TERM_NAMES), dev, slip_window_steps=slip_window_steps)
        self._giver = GiverMotion.allocate(n, len(scene.giver.arm_coords), dev)
        self._tool_target = wp.zeros(n, dtype=wp.transform, device=dev)
        self._jacobian = wp.zeros((n, 6, len(scene.receiver.arm_coords)), dtype=wp.float32, device=dev)
        self._actions = wp.zeros((n, ACTION_DIM), dtype=wp.float32, device=dev)
        self._bad_actions = wp.zeros(n, dtype=wp.int32, device=dev)
        self._reward = wp.zeros(n, dtype=wp.float32, device=dev)
        self._terms = wp.zeros((n, len(REWARD_TERM_NAMES)), dtype=wp.float32, device=dev)
        self._success = wp.zeros(n, dtype=wp.bool, device=dev)
        self._outcome = wp.zeros(n, dtype=wp.int32, device=dev)
        self._dones = wp.zeros(n, dtype=wp.int64, device=dev)
        self._time_outs = wp.zeros(n, dtype=wp.bool, device=dev)
        self._log_sum = wp.zeros(len(ek.EPISODE_LOG_KEYS), dtype=wp.float32, device=dev)
        self._log_count = wp.zeros(len(ek.EPISODE_LOG_KEYS), dtype=wp.float32, device=dev)
        self._policy_obs = wp.zeros((n, POLICY_OBS_DIM), dtype=wp.float32, device=dev)
        self._exact_policy_obs = wp.zeros_like(self._policy_obs)  # for exact_policy_observations()
        touch_dim = len(HAND_JOINTS) + s  # the critic group holds the touch group's columns too
        critic_dim = fk.CRITIC_FIXED_COLUMNS + touch_dim
        self._critic_obs = wp.zeros((n, critic_dim), dtype=wp.float32, device=dev) if cfg.task.critic_obs else None
        self._touch_obs = wp.zeros((n, touch_dim), dtype=wp.float32, device=dev) if cfg.task.touch_obs else None
        self._giver_obs = wp.zeros((n, fk.GIVER_OBS_DIM), dtype=wp.float32, device=dev) if cfg.task.giver_obs else None

        self._t = {name: wp.to_torch(a) for name, a in (
            ("actions", self._actions), ("bad_actions", self._bad_actions), ("reward", self._reward),
            ("dones", self._dones), ("time_outs", self._time_outs), ("log_sum", self._log_sum),
            ("log_count", self._log_count), ("policy", self._policy_obs), ("length", self._episode.length),
        )}  # fmt: skip
        for group, obs in (("critic", self._critic_obs), ("touch", self._touch_obs), ("giver", self._giver_obs)):
            if obs is not None:
                self._t[group] = wp.to_torch(obs)
        if cfg.task.object_obs:  # a constant of the env: no kernel, copied out like the others
            self._t["object"] = torch.tensor([object_features(cfg.object.name)], device=self.device).repeat(n, 1)
        self._graph = None
        self._step_count = 0
        self.reset()

        def set_target() -> None:
            # The receiver starts from the same joints every episode: its start hand frame is fixed.
            wp.copy(self._frames.target, self._frames.hand)
            self._evaluate_frames()

        self._on_warp_stream(set_target)

    # ------------------------------------------------------------------ setup
    def _task_params(self) -> fk.TaskParams:
        scene, t = self.scene, self.cfg.task
        p = fk.TaskParams()
        p.bodies_per_world, p.coords_per_world = scene.bodies_per_world, scene.coords_per_world
        p.tool_body, p.object_body = scene.receiver.palm_body, scene.object_body
        p.giver_palm_body = scene.giver.palm_body
        first_arm_joint = self._joint_of_dof(scene.receiver.arm_dofs[0])
        p.base_body = int(scene.model.joint_parent.numpy()[first_arm_joint])
        p.action_gain = t.action_gain
        p.translation_step, p.rotation_step = t.tool_translation_step, t.tool_rotation_step
        p.obs_rounding, p.max_episode_length = t.synergy_obs_rounding, t.episode_length
        p.drop_height, p.tool_min_height, p.tool_max_speed = t.drop_height, t.tool_min_height, t.tool_max_speed
        p.object_max_distance = t.object_max_distance
        p.success_distance, p.giver_release_force = t.success_distance, t.giver_release_force
        p.slip_speed = t.slip_speed
        p.giver_release_speed = t.giver_release_speed
        p.success_counts_as_timeout = int(t.success_counts_as_timeout)
        p.control_dt = self.cfg.sim.control_dt
        p.grasp_symmetry = self.cfg.object.axial_symmetry if t.symmetric_grasp else 1
        # the object's long axis (its local z) in the grasp frame
        p.grasp_symmetry_axis = wp.quat_rotate_inv(wp.normalize(wp.quat(*t.grasp_frame_quat)), wp.vec3(0.0, 0.0, 1.0))
        return p

    def _observation_noise(self) -> fk.ObservationNoise:
        c, noise = self.cfg.obs_noise, fk.ObservationNoise()
        noise.tool_position, noise.tool_rotation = c.tool_position, c.tool_rotation
        noise.object_position, noise.object_rotation, noise.synergy = c.object_position, c.object_rotation, c.synergy
        noise.seed = self.cfg.seed + 1  # apart from the reset draws, seeded by seed itself
        return noise

    def _joint_of_dof(self, dof: int) -> int:
        """The revolute joint owning ``dof`` (fixed joints before it share its ``joint_qd_start``)."""
        model = self.scene.model
        revolute = model.joint_type.numpy() == int(newton.JointType.REVOLUTE)
        return int(np.flatnonzero((model.joint_qd_start.numpy()[: model.joint_count] == dof) & revolute)[0])

    def _arm_tables(self, layout: RobotLayout, damping: float) -> dict:
        dev = self.scene.device
        return {
            "damping": damping,
            "joints": wp.array([self._joint_of_dof(d) for d in layout.arm_dofs], dtype=wp.int32, device=dev),
            "coords": wp.array(layout.arm_coords.astype(np.int32), device=dev),
            "tool_body": layout.palm_body,
        }

    # ------------------------------------------------------------------ device program
    def _arm_ik(self, arm: dict, target: wp.array, jacobian: wp.array) -> None:
        scene, st = self.scene, self.scene.state
        launch_compute_arm_jacobian(
            body_q=st.body_q, joint_X_c=scene.model.joint_X_c, joint_axis=scene.model.joint_axis,
            joint_child=scene.model.joint_child, joint_qd_start=scene.model.joint_qd_start, arm_joints=arm["joints"],
            joints_per_world=scene.model.joint_count // self.num_envs, bodies_per_world=scene.bodies_per_world,
            tool_body=arm["tool_body"], jacobian=jacobian,
        )  # fmt: skip
        launch_apply_dls_step(
            jacobian=jacobian, body_q=st.body_q, target_pose=target, bodies_per_world=scene.bodies_per_world,
            tool_body=arm["tool_body"], joint_q=st.joint_q, arm_coords=arm["coords"],
            coords_per_world=scene.coords_per_world, damping=arm["damping"],
            joint_target_q=scene.control.joint_target_q,
        )  # fmt: skip

    def _evaluate_frames(self) -> None:
        f = self._frames
        fk.launch_compute_task_frames(
            body_q=self.scene.state.body_q, receiver_knuckles=self._knuckles["receiver"],
            giver_knuckles=self._knuckles["giver"], hand_frame_offset=self._hand_frame_offset,
            grasp_in_object=self._grasp_in_object, params=self._params, frames=f,
        )  # fmt: skip
        launch_compute_reward_distances(
            hand_pose=f.hand, back_pose=f.back, grasp_pose=f.grasp, target_pose=f.target,
            params=self._distance_params, hand_distance=f.hand_distance, back_distance=f.back_distance,
            target_distance=f.target_distance,
        )  # fmt: skip

    def _step_section(self) -> None:
        scene, st, rs, f = self.scene, self.scene.state, self._reward_state, self._frames
        fk.launch_apply_actions(
            actions=self._actions, body_q=st.body_q, joint_q=st.joint_q, hand=self._hand,
            giver_hand_coords=self._giver_hand_coords, giver_open_q=self._giver_open_q, grasped=rs.grasped,
            params=self._params, tool_target=self._tool_target, joint_target_q=scene.control.joint_target_q,
            bad_action_count=self._bad_actions,
        )  # fmt: skip
        self._arm_ik(self._receiver_arm, self._tool_target, self._jacobian)
        pert = self.cfg.perturbation
        if pert.name == "moving_giver":
            ek.launch_move_giver_target(
                nominal=self.bank.home_palm, position_range=wp.vec3(*self.cfg.task.giver_position_range),
                rotation_range=wp.vec3(*self.cfg.task.giver_rotation_range), angular_speed=pert.angular_speed,
                dt=self.cfg.sim.control_dt, giver=self._giver,
            )  # fmt: skip
            self._arm_ik(self._giver_arm, self._giver.target, self._giver.jacobian)
        scene.simulate()
        self._evaluate_frames()
        launch_aggregate_contacts(
            force=scene.receiver_sensor_force, force_threshold=self.cfg.reward.contact_force_threshold,
            weight_units=self._contact_units, thumb_mask=self._contact_thumb,
            grasp_threshold_units=self.cfg.reward.grasp_threshold_units, contact=self._contact,
            weighted=self._contact_sums[0], count=self._contact_sums[1], thumb_weighted=self._contact_sums[2],
            nonthumb_weighted=self._contact_sums[3], grasp=self._grasp_now,
        )  # fmt: skip
        ek.launch_update_episode_end(
            scene=scene, target_distance=f.target_distance, grasp_now=self._grasp_now, grasped=rs.grasped,
            params=self._params, episode=self._episode, success=self._success, outcome=self._outcome,
        )  # fmt: skip
        launch_compute_handover_reward(
            hand_distance=f.hand_distance, back_distance=f.back_distance, target_distance=f.target_distance,
            robots_distance=f.robots_distance, object_distance=f.object_distance, contact=self._contact,
            contact_weight_units=self._contact_units, contact_thumb_mask=self._contact_thumb, success=self._success,
            slipped=self._episode.slipped, params=self._reward_params, state=rs, reward=self._reward, terms=self._terms,
        )  # fmt: skip
        ek.launch_record_episode_end(
            outcome=self._outcome, terms=self._terms, grasped=rs.grasped, hand_distance=f.hand_distance,
            target_distance=f.target_distance, giver_object_force=scene.giver_object_force,
            overflow_count=scene.overflow_count, iteration_limit_count=scene.iteration_limit_count,
            params=self._params, reward=self._reward,
            episode=self._episode, dones=self._dones, time_outs=self._time_outs, reset_mask=scene.reset_mask,
            log_sum=self._log_sum, log_count=self._log_count,
        )  # fmt: skip
        if self._bank_endings is not None:  # before the reset draws the ended worlds' next entries
            ek.launch_count_bank_endings(reset_mask=scene.reset_mask, outcome=self._outcome,
                                         bank_index=self._episode.bank_index,
                                         bank_endings=self._bank_endings)  # fmt: skip
        self._reset_section()

    def _reset_section(self, *, all_worlds: bool = False) -> None:
        """Reset the worlds of ``scene.reset_mask`` (all of them if asked), then compute observations."""
        scene, pert = self.scene, self.cfg.perturbation
        if all_worlds:
            scene.reset_mask.fill_(True)
        ek.launch_prepare_reset(
            reset_mask=scene.reset_mask, seed=self.cfg.seed, home_q=self._home_q, home_target_q=self._home_target_q,
            bank=self.bank, bank_draw_order=self._bank_draw_order, bank_draw_count=self._bank_draw_count,
            bank_draw_cdf=self._bank_draw_cdf,
            giver_arm_coords=self._giver_arm_coords, object_coords=self._object_coords,
            linear_speed=pert.linear_speed, angular_speed=pert.angular_speed, params=self._params,
            episode=self._episode, reset_joint_q=scene.reset_joint_q, reset_target_q=scene.reset_target_q,
            giver=self._giver,
        )  # fmt: skip
        scene.reset_worlds()
        self._evaluate_frames()
        f = self._frames
        launch_reset_reward_state(mask=scene.reset_mask, hand_distance=f.hand_distance, state=self._reward_state)
        ek.launch_reset_giver_slip(reset_mask=scene.reset_mask, body_q=scene.state.body_q, params=self._params,
                                   episode=self._episode)  # fmt: skip
        self._compute_policy_observations(self._noise, self._policy_obs)
        if self._critic_obs is not None:
            fk.launch_compute_critic_observations(
                body_q=scene.state.body_q, body_qd=scene.state.body_qd, joint_q=scene.state.joint_q, hand=self._hand,
                frames=f, contact=self._contact, reset_mask=scene.reset_mask, phase=self._reward_state.phase,
                grasped=self._reward_state.grasped, hand_distance=f.hand_distance,
                target_distance=f.target_distance, episode_length=self._episode.length, params=self._params,
                obs=self._critic_obs,
            )  # fmt: skip
        if self._touch_obs is not None:
            fk.launch_compute_touch_observations(joint_q=scene.state.joint_q, hand=self._hand, contact=self._contact,
                                                 reset_mask=scene.reset_mask, params=self._params,
                                                 obs=self._touch_obs)  # fmt: skip
        if self._giver_obs is not None:
            fk.launch_compute_giver_observations(
                frames=f, giver_object_force=scene.giver_object_force, reset_mask=scene.reset_mask,
                episode=self._episode, params=self._params, noise=self._noise, obs=self._giver_obs,
            )  # fmt: skip

    def _compute_policy_observations(self, noise: fk.ObservationNoise, obs: wp.array) -> None:
        """The 17 policy values of the current states, with ``noise``, into ``obs``."""
        fk.launch_compute_policy_observations(frames=self._frames, joint_q=self.scene.state.joint_q,
                                              hand=self._hand, episode=self._episode, params=self._params,
                                              noise=noise, obs=obs)  # fmt: skip

    def _on_warp_stream(self, work) -> None:
        """Run ``work`` (Warp launches) ordered after torch's pending work and before torch's next."""
        dev = self.scene.device
        if not dev.is_cuda:
            work()
            return
        torch_stream = wp.stream_from_torch(torch.cuda.current_stream(dev.ordinal))
        wp.get_stream(dev).wait_stream(torch_stream)  # events only: no host synchronisation
        work()
        torch_stream.wait_stream(wp.get_stream(dev))

    def _launch_step(self) -> None:
        if not self.cfg.sim.use_graph:
            self._step_section()
            return
        if self._graph is None:
            with wp.ScopedCapture(device=self.scene.device) as capture:
                self._step_section()
            self._graph = capture.graph
        wp.capture_launch(self._graph)

    # ------------------------------------------------------------------ VecEnv
    @property
    def episode_length_buf(self) -> torch.Tensor:
        """Steps taken in each world's current episode, int64, shape (num_envs,); assignable."""
        return self._t["length"]

    @episode_length_buf.setter
    def episode_length_buf(self, value: torch.Tensor) -> None:
        # The captured step reads this buffer: copy into it, never rebind it.
        self._t["length"].copy_(value)

    def get_observations(self) -> TensorDict:
        """Fresh copies of the observation groups: ``policy`` (N, 17) and, if configured, ``critic``, ``touch``,
        ``giver`` and ``object``."""
        groups = {group: self._t[group].clone() for group in OBS_GROUPS if group in self._t}
        return TensorDict(groups, batch_size=[self.num_envs], device=self.device)

    def exact_policy_observations(self) -> torch.Tensor:
        """The ``policy`` values of the current states without ``obs_noise`` (N, 17), a fresh tensor.

        For a teacher that labels what a noisy student saw (:mod:`handover.imitate`); without noise they
        equal ``policy``. Computed on demand, outside the captured step, so training pays nothing for it.
        """
        no_noise = fk.ObservationNoise()  # all stds 0: the kernel then leaves every value bit-identical
        self._on_warp_stream(lambda: self._compute_policy_observations(no_noise, self._exact_policy_obs))
        return wp.to_torch(self._exact_policy_obs).clone()

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        """Apply ``actions`` (num_envs, 9) for one policy step; see :class:`rsl_rl.env.VecEnv`.

        Returns observations after the reset of the worlds that ended, rewards (N,), dones (N,) int64 and
        extras with ``time_outs`` (N,) bool and, every ``task.log_interval`` steps, ``log``.

        Raises:
            ValueError: on a wrong shape, or (at the next read) on non-finite actions.
        """
        expected = f"a torch.Tensor of shape (num_envs, {ACTION_DIM}) = ({self.num_envs}, {ACTION_DIM})"
        if not isinstance(actions, torch.Tensor):
            raise ValueError(f"actions must be {expected}, got {type(actions).__name__}")
        if tuple(actions.shape) != (self.num_envs, ACTION_DIM):
            raise ValueError(f"actions must be {expected}, got {tuple(actions.shape)}")
        if not actions.is_floating_point():
            raise ValueError(f"actions must be floating point, got {actions.dtype}")
        self._t["actions"].copy_(actions)
        self._on_warp_stream(self._launch_step)
        self._step_count += 1
        extras: dict = {"time_outs": self._t["time_outs"].clone()}
        if self._step_count % self.cfg.task.log_interval == 0:
            extras["log"] = self._read_log()
        return self.get_observations(), self._t["reward"].clone(), self._t["dones"].clone(), extras

    def reset(self) -> TensorDict:
        """Start a new episode in every world; returns the observations."""
        def work() -> None:
            for array in (self._episode.length, self._bad_actions, self._episode.terms):
                array.zero_()
            self._episode.grasp_step.fill_(-1)
            self._reset_section(all_worlds=True)

        self._on_warp_stream(work)
        return self.get_observations()

    def restart(self) -> TensorDict:
        """:meth:`reset` into the episodes the first ``reset()`` of a fresh env of the same config starts.

        Each world's episode count (which seeds its reset draws and observation noise) goes back to the one
        the constructor's reset leaves, so the same seed gives the same episodes however often an env is
        restarted: repeated held-out evaluations (:func:`handover.evaluation.run_episodes`) compare policies on
        the same episodes.
        """
        self._on_warp_stream(lambda: self._episode.count.fill_(1))  # the constructor's reset() drew count 0
        return self.reset()

    def _read_log(self) -> dict[str, float]:
        """Host read (one sync): raise on non-finite actions, else the mean statistics since the last read."""
        bad = torch.nonzero(self._t["bad_actions"]).flatten().tolist()
        if bad:
            self._t["bad_actions"].zero_()
            raise ValueError(f"non-finite actions (NaN or Inf) for worlds {bad} within the last "
                             f"{self.cfg.task.log_interval} step(s); they were applied as zero")  # fmt: skip
        sums, counts = torch.stack([self._t["log_sum"], self._t["log_count"]]).cpu().numpy()  # a copy
        self._t["log_sum"].zero_()
        self._t["log_count"].zero_()
        means = {key: float(s / c) for key, s, c in zip(ek.EPISODE_LOG_KEYS, sums, counts, strict=True) if c > 0}
        curriculum = self.cfg.curriculum
        if curriculum.name == "giver_box":
            self._advance_curriculum(means.get(SUCCESS_KEY, 0.0), int(counts[ek.EPISODE_LOG_KEYS.index(SUCCESS_KEY)]))
        if curriculum.name == "failure_weighted":
            means.update(self._draw_by_failures(self._bank_endings.numpy(), keep=curriculum.decay))
        if curriculum.name != "none":
            means["/curriculum/level"] = self.curriculum_level
        return means

    # ------------------------------------------------------------------ curriculum
    def _set_curriculum_level(self, level: float) -> None:
        """Draw resets from the first ``level`` fraction of the ordered bank (at least one entry)."""
        self.curriculum_level = min(1.0, level)
        self._curriculum_window = [0.0, 0]  # successes and episodes ended since the level was last judged
        entries = self._bank_draw_order.shape[0]
        count = max(1, min(entries, math.ceil(self.curriculum_level * entries - 1e-9)))
        self._on_warp_stream(lambda: self._bank_draw_count.fill_(count))

    def _advance_curriculum(self, success_rate: float, episodes: int) -> None:
        """Add one log read's endings to the current window; once it holds ``min_episodes``, raise the level if
        its success rate reaches the threshold, and start a new window. Windows span reads because one read
        (one iteration) ends only a few episodes with few worlds (CPU runs)."""
        c = self.cfg.curriculum
        self._curriculum_window[0] += success_rate * episodes
        self._curriculum_window[1] += episodes
        successes, ended = self._curriculum_window
        if ended < c.min_episodes:
            return
        self._curriculum_window = [0.0, 0]
        if successes / ended >= c.success_threshold and self.curriculum_level < 1.0:
            self._set_curriculum_level(self.curriculum_level + c.step)
            log.info("curriculum: %s giver box level %.2f (success %.2f over %d episodes)", self.cfg.object.name,
                     self.curriculum_level, successes / ended, ended)  # fmt: skip

    def _draw_by_failures(self, endings: np.ndarray, *, keep: float = 1.0) -> dict[str, float]:
        """``failure_weighted``: draw from the next resets on by the failure rates of ``endings`` (per bank entry:
        episodes, failures) and count on from ``keep`` of them; returns the log's failure rates, the bank's mean
        and the draw's."""
        c = self.cfg.curriculum
        rate = (endings[:, 1] + c.prior_failure * c.prior_episodes) / (endings[:, 0] + c.prior_episodes)
        weight = c.floor + rate
        cdf, kept = np.cumsum(weight).astype(np.float32), (keep * endings).astype(np.float32)

        def upload() -> None:
            self._bank_draw_cdf.assign(cdf)
            self._bank_endings.assign(kept)

        self._on_warp_stream(upload)
        return {"/curriculum/failure_rate": float(rate.mean()),
                "/curriculum/drawn_failure_rate": float(weight @ rate / weight.sum())}  # fmt: skip

    def state_dict(self) -> dict:
        """Env state a resumed run restores (saved in the checkpoints): the curriculum and its level, and
        ``failure_weighted``'s counts per bank entry; nothing without a curriculum."""
        if self.cfg.curriculum.name == "none":
            return {}
        state = {"curriculum": self.cfg.curriculum.name, "curriculum_level": self.curriculum_level}
        if self._bank_endings is not None:
            state["bank_endings"] = wp.to_torch(self._bank_endings).cpu().clone()
        return state

    def load_state_dict(self, state: dict) -> None:
        """Restore what :meth:`state_dict` returned; takes effect from the next resets. From a multi-object
        run's state (by object, :class:`~handover.task.multi_object.MultiObjectEnv`) this object's entry;
        none there (the run did not train on it) keeps the configured start.

        A level is restored only into the curriculum that reached it: a run started from a checkpoint of
        another curriculum, or of none (``handover.imitate``'s), begins at ``curriculum.start_level``."""
        state = state.get(self.cfg.object.name, state)
        name = self.cfg.curriculum.name
        if name == "none" or "curriculum_level" not in state:
            return
        saved = state.get("curriculum")
        if saved != name:
            origin = f"curriculum={saved}'s" if saved else "a checkpoint's without the curriculum's name"
            log.info("curriculum: level %.2f is %s, not curriculum=%s's; starting at %.2f",
                     state["curriculum_level"], origin, name, self.curriculum_level)  # fmt: skip
            return
        self._set_curriculum_level(float(state["curriculum_level"]))
        endings = state.get("bank_endings")
        if self._bank_endings is None or endings is None:
            return
        if tuple(endings.shape) != tuple(self._bank_endings.shape):
            log.info("curriculum: the saved counts cover %d bank entries, this bank has %d; counting afresh",
                     endings.shape[0], self._bank_endings.shape[0])  # fmt: skip
            return
        self._draw_by_failures(endings.double().numpy())

    # ------------------------------------------------------------------ inspection
    def task_views(self) -> dict[str, torch.Tensor]:
        """Zero-copy torch views of the task state (base frame poses as (p, q xyzw)), for tools and tests."""
        f, rs = self._frames, self._reward_state
        arrays = {"tool": f.tool, "hand": f.hand, "grasp": f.grasp, "giver": f.giver, "target": f.target,
                  "hand_distance": f.hand_distance, "target_distance": f.target_distance, "grasped": rs.grasped,
                  "phase": rs.phase, "outcome": self._outcome, "giver_target": self._giver.target,
                  "bank_index": self._episode.bank_index, "episode_count": self._episode.count,
                  "grasp_step": self._episode.grasp_step, "slipped": self._episode.slipped,
                  "contact": self._contact}  # fmt: skip
        return {name: wp.to_torch(a) for name, a in arrays.items()}
