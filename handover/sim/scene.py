"""The vectorised handover scene: N identical worlds of giver, receiver and object on MuJoCo-Warp.

One world holds the giver (UR5e + Allegro, base at ``giver_base_pos``), the receiver (Gen3 +
Allegro) and the object, all loaded from the committed USD layers; worlds are replicated and never
interact; the ground plane is global. :class:`HandoverScene` owns the Newton model, solver, the
single ``State`` that is stepped in place, the ``Control`` and the contact sensing, and exposes
them as zero-copy torch views shaped ``(num_envs, ...)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import newton
import numpy as np
import warp as wp

from handover.assets import GIVER, RECEIVER, SENSOR_LINKS, object_usd_path, robot_usd_path, schema_resolvers
from handover.assets.robots import HAND_JOINTS, RobotSpec
from handover.sim.config import ObjectConfig, SceneConfig, SimConfig
from handover.sim.contacts import (
    ITERATION_LIMIT_BITS,
    ROLE_GIVER,
    ROLE_GIVER_HAND,
    ROLE_GROUND,
    ROLE_OBJECT,
    ROLE_RECEIVER,
    accumulate_contact_forces,
    count_solver_flags,
)


@dataclass(frozen=True)
class RobotLayout:
    """Where one robot's joints and key bodies sit inside a world (indices relative to the world)."""

    arm_coords: np.ndarray
    """Arm joint coordinate indices, base to flange, shape (arm_dof,)."""
    hand_coords: np.ndarray
    """Hand joint coordinate indices in the paper's order (ff, mf, rf, th; j0-j3), shape (16,)."""
    arm_dofs: np.ndarray
    hand_dofs: np.ndarray
    palm_body: int
    """Body index of the palm (the tool frame)."""
    link_bodies: dict[str, int]
    """Body index of every hand link by its menagerie name (``palm``, ``ff_proximal``, ...)."""


def _last_component(label: str) -> str:
    return label.replace("/", " ").split()[-1]


def _find(labels: list[str], start: int, stop: int, name: str, what: str) -> int:
    """Index of the one label in ``labels[start:stop]`` whose last path component is ``name``."""
    hits = [i for i in range(start, stop) if _last_component(labels[i]) == name]
    if len(hits) != 1:
        raise RuntimeError(f"expected one {what} named {name!r}, found {len(hits)}")
    return hits[0]


class HandoverScene:
    """N worlds of the handover scene with graph-captured stepping and masked resets."""

    def __init__(self, sim: SimConfig, scene: SceneConfig, obj: ObjectConfig):
        if not isinstance(sim.num_envs, int) or sim.num_envs <= 0:
            raise ValueError(f"num_envs must be a positive integer, got {sim.num_envs!r}")
        self.sim_cfg, self.scene_cfg, self.object_cfg = sim, scene, obj
        self.num_envs = sim.num_envs
        self.device = wp.get_device(sim.device)

        world, spans = self._build_world()
        builder = newton.ModelBuilder()
        newton.solvers.SolverMuJoCo.register_custom_attributes(builder)
        builder.replicate(world, self.num_envs)
        builder.add_ground_plane()
        self.model = builder.finalize(device=self.device)

        self.bodies_per_world = world.body_count
        self.coords_per_world = world.joint_coord_count
        self.dofs_per_world = world.joint_dof_count
        self.giver = self._robot_layout(world, GIVER, spans["giver"])
        self.receiver = self._robot_layout(world, RECEIVER, spans["receiver"])
        self.object_body = spans["object"][0]
        self.object_coords = np.arange(spans["object_coords"][0], spans["object_coords"][1])
        self._apply_drives()

        s = sim.solver
        self.solver = newton.solvers.SolverMuJoCo(
            self.model,
            solver=s.solver,
            integrator=s.integrator,
            cone=s.cone,
            impratio=s.impratio,
            iterations=s.iterations,
            ls_iterations=s.ls_iterations,
            njmax=s.njmax,
            nconmax=s.nconmax,
            enable_multiccd=s.multiccd,
        )
        if not s.print_iteration_limits:
            # Counted per episode from the OVERFLOW observable either way (/episode/iteration_limit_steps);
            # MuJoCo-Warp prints one line per world and physics step that stops at a limit.
            self.solver.mjw_model.opt.warn_overflow &= ~ITERATION_LIMIT_BITS
        self.state = self.model.state()
        self.control = self.model.control()
        pipeline = newton.CollisionPipeline(self.model, rigid_contact_max=self.solver.get_max_contact_count())
        self.contacts = pipeline.contacts()
        kinds = {newton.solvers.SolverBase.ObservableKind.CONTACT_F, self.solver.ObservableKind.OVERFLOW}
        self.observables = self.solver.observables(kinds, contacts=self.contacts)
        self._setup_contact_roles(world, spans)
        self._setup_reset_buffers()
        self._graph = None

    # ------------------------------------------------------------------ build
    def _build_world(self) -> tuple[newton.ModelBuilder, dict[str, tuple[int, int]]]:
        """One world: giver, receiver, object; returns it with each part's body span and the object's coords."""
        cfg = self.scene_cfg
        world = newton.ModelBuilder()
        newton.solvers.SolverMuJoCo.register_custom_attributes(world)
        spans: dict[str, tuple[int, int]] = {}
        robots = (
            (GIVER, cfg.giver_base_pos, self.sim_cfg.giver_friction),
            (RECEIVER, cfg.receiver_base_pos, self.sim_cfg.receiver_friction),
        )
        for robot, base, friction in robots:
            b0, s0 = world.body_count, world.shape_count
            world.add_usd(
                str(robot_usd_path(robot.name)),
                xform=wp.transform(wp.vec3(*base), wp.quat_identity()),
                load_visual_shapes=False,
                schema_resolvers=schema_resolvers(),
            )
            spans[robot.name] = (b0, world.body_count)
            for s in range(s0, world.shape_count):
                world.shape_material_mu[s] = friction
        b0, s0, c0 = world.body_count, world.shape_count, world.joint_coord_count
        object_path = str(object_usd_path(self.object_cfg.name))
        world.add_usd(object_path, load_visual_shapes=False, schema_resolvers=schema_resolvers())
        spans["object"] = (b0, world.body_count)
        spans["object_coords"] = (c0, world.joint_coord_count)
        obj = self.object_cfg
        # The layer stores the default mass; inertia scales with mass at fixed geometry.
        scale = obj.mass / world.body_mass[b0]
        world.body_mass[b0] = obj.mass
        world.body_inertia[b0] = wp.mat33(world.body_inertia[b0]) * scale
        world.body_inv_mass[b0] = 1.0 / obj.mass
        world.body_inv_inertia[b0] = wp.inverse(world.body_inertia[b0])
        for s in range(s0, world.shape_count):
            world.shape_material_mu[s] = obj.friction
        return world, spans

    def _robot_layout(self, world: newton.ModelBuilder, robot: RobotSpec, span: tuple[int, int]) -> RobotLayout:
        joint_labels, body_labels = world.joint_label, world.body_label
        j_lo, j_hi = self._joint_span(world, span)

        def coord(name: str) -> tuple[int, int]:
            j = _find(joint_labels, j_lo, j_hi, name.split("/")[-1], f"{robot.name} joint")
            return world.joint_q_start[j], world.joint_qd_start[j]

        arm = [coord(n) for n in robot.arm_joints]
        hand = [coord(n) for n in robot.hand_joints]
        links = {name: _find(body_labels, *span, name, f"{robot.name} link") for name in ("palm", *SENSOR_LINKS)}
        return RobotLayout(
            arm_coords=np.array([c for c, _ in arm]),
            hand_coords=np.array([c for c, _ in hand]),
            arm_dofs=np.array([d for _, d in arm]),
            hand_dofs=np.array([d for _, d in hand]),
            palm_body=links["palm"],
            link_bodies=links,
        )

    @staticmethod
    def _joint_span(world: newton.ModelBuilder, span: tuple[int, int]) -> tuple[int, int]:
        joints = [j for j, child in enumerate(world.joint_child) if span[0] <= child < span[1]]
        return min(joints), max(joints) + 1

    def _world_indices(self, per_world: np.ndarray, stride: int) -> np.ndarray:
        """Global indices of a per-world index set, shape (num_envs, len(per_world))."""
        return (np.arange(self.num_envs)[:, None] * stride + np.asarray(per_world)[None, :]).astype(np.int32)

    def _apply_drives(self) -> None:
        """Write the configured PD gains and effort limits of arms and hands into the model."""
        ke = self.model.joint_target_ke.numpy()
        kd = self.model.joint_target_kd.numpy()
        effort = self.model.joint_effort_limit.numpy()
        armature = self.model.joint_armature.numpy()
        cfg = self.sim_cfg
        for dofs, drive in (
            (self.giver.arm_dofs, cfg.giver_arm_drive),
            (self.giver.hand_dofs, cfg.giver_hand_drive),
            (self.receiver.arm_dofs, cfg.receiver_arm_drive),
            (self.receiver.hand_dofs, cfg.receiver_hand_drive),
        ):
            idx = self._world_indices(dofs, self.dofs_per_world).ravel()
            ke[idx], kd[idx], effort[idx] = drive.stiffness, drive.damping, drive.effort
            if drive.armature is not None:
                armature[idx] = drive.armature
        self.model.joint_target_ke.assign(ke)
        self.model.joint_target_kd.assign(kd)
        self.model.joint_effort_limit.assign(effort)
        self.model.joint_armature.assign(armature)

    def _setup_contact_roles(self, world: newton.ModelBuilder, spans: dict[str, tuple[int, int]]) -> None:
        shapes = world.shape_count
        role = np.zeros(shapes, dtype=np.int32)
        sensor = np.full(shapes, -1, dtype=np.int32)
        giver_hand = set(self.giver.link_bodies.values())
        for s in range(shapes):
            body = world.shape_body[s]
            if spans["receiver"][0] <= body < spans["receiver"][1]:
                role[s] = ROLE_RECEIVER
            elif spans["giver"][0] <= body < spans["giver"][1]:
                role[s] = ROLE_GIVER_HAND if body in giver_hand else ROLE_GIVER
            elif spans["object"][0] <= body < spans["object"][1]:
                role[s] = ROLE_OBJECT
        sensor_of_body = {self.receiver.link_bodies[name]: k for k, name in enumerate(SENSOR_LINKS)}
        for s in range(shapes):
            sensor[s] = sensor_of_body.get(world.shape_body[s], -1)
        # Replicate per world; the ground plane is the last, global shape.
        n = self.num_envs
        role_all = np.concatenate([np.tile(role, n), [ROLE_GROUND]]).astype(np.int32)
        sensor_all = np.concatenate([np.tile(sensor, n), [-1]]).astype(np.int32)
        assert role_all.shape[0] == self.model.shape_count, "ground plane must be the only global shape"
        dev = self.device
        self._shape_role = wp.array(role_all, dtype=wp.int32, device=dev)
        self._shape_sensor = wp.array(sensor_all, dtype=wp.int32, device=dev)
        self.receiver_sensor_force = wp.zeros((n, len(SENSOR_LINKS)), dtype=wp.float32, device=dev)
        """Force [N] on each receiver-hand sensor link from the object, shape (num_envs, len(SENSOR_LINKS))."""
        self.giver_object_force = wp.zeros(n, dtype=wp.float32, device=dev)
        """Force [N] between the giver's hand links and the object, shape (num_envs,)."""
        self.object_ground_force = wp.zeros(n, dtype=wp.float32, device=dev)
        self.receiver_ground_force = wp.zeros(n, dtype=wp.float32, device=dev)
        self.receiver_giver_force = wp.zeros(n, dtype=wp.float32, device=dev)
        self.overflow_count = wp.zeros(n, dtype=wp.int32, device=dev)
        """Physics steps whose contact/constraint buffers overflowed, per world since its last reset."""
        self.iteration_limit_count = wp.zeros(n, dtype=wp.int32, device=dev)
        """Physics steps that stopped at the solver's or line search's iteration limit, per world since
        its last reset."""

    # ------------------------------------------------------------------ stepping
    def simulate(self) -> None:
        """One control step, launched eagerly: the body that :meth:`step` captures, and that the task
        layer records inside its own, larger graph."""
        dt = self.sim_cfg.dt
        for substep in range(self.sim_cfg.substeps):
            if substep == self.sim_cfg.substeps - 1:
                for force in self._contact_outputs():
                    force.zero_()
            self.solver.step(self.state, self.state, self.control, self.contacts, dt, observables=self.observables)
            wp.launch(
                count_solver_flags,
                dim=self.num_envs,
                inputs=[self.observables.overflow],
                outputs=[self.overflow_count, self.iteration_limit_count],
                device=self.device,
            )
        # Contacts of the last physics step of the control step are the ones the task sees.
        wp.launch(
            accumulate_contact_forces,
            dim=self.contacts.rigid_contact_max,
            inputs=[
                self.contacts.rigid_contact_count,
                self.contacts.rigid_contact_shape0,
                self.contacts.rigid_contact_shape1,
                self.observables.contact_f,
                self._shape_role,
                self._shape_sensor,
                self.model.shape_world,
            ],
            outputs=list(self._contact_outputs()),
            device=self.device,
        )

    def _contact_outputs(self) -> tuple[wp.array, ...]:
        return (
            self.receiver_sensor_force,
            self.giver_object_force,
            self.object_ground_force,
            self.receiver_ground_force,
            self.receiver_giver_force,
        )

    def step(self) -> None:
        """Advance every world by one control step (``substeps`` physics steps)."""
        if not self.sim_cfg.use_graph:
            self.simulate()
            return
        if self._graph is None:
            with wp.ScopedCapture(device=self.device) as capture:
                self.simulate()
            self._graph = capture.graph
        wp.capture_launch(self._graph)

    # ------------------------------------------------------------------ resets
    def _setup_reset_buffers(self) -> None:
        n = self.num_envs
        self.reset_joint_q = wp.zeros(n * self.coords_per_world, dtype=wp.float32, device=self.device)
        """Joint coordinates that :meth:`reset_worlds` writes into the masked worlds' state."""
        self.reset_target_q = wp.zeros(n * self.coords_per_world, dtype=wp.float32, device=self.device)
        """Joint targets that :meth:`reset_worlds` writes into the masked worlds' control."""
        self.reset_mask = wp.zeros(n, dtype=wp.bool, device=self.device)
        self._solver_mask = wp.zeros(n + 1, dtype=wp.bool, device=self.device)
        self._articulation_mask = wp.zeros(self.model.articulation_count, dtype=wp.bool, device=self.device)
        self._articulations_per_world = self.model.articulation_count // n

    def reset_all_worlds(self, joint_q: np.ndarray, target_q: np.ndarray) -> None:
        """Reset every world to the same joint coordinates ``joint_q`` and targets ``target_q``,
        each shape (coords_per_world,)."""
        self.reset_joint_q.assign(np.tile(joint_q, self.num_envs).astype(np.float32))
        self.reset_target_q.assign(np.tile(target_q, self.num_envs).astype(np.float32))
        self.reset_mask.fill_(True)
        self.reset_worlds()

    def reset_worlds(self) -> None:
        """Put the worlds selected by ``reset_mask`` at ``reset_joint_q`` at rest, targets ``reset_target_q``.

        The other worlds are left bit-identical. Everything stays on the device.
        """
        wp.launch(
            _expand_reset_mask,
            dim=self.num_envs,
            inputs=[self.reset_mask, self._articulations_per_world],
            outputs=[self._solver_mask, self._articulation_mask],
            device=self.device,
        )
        self.solver.reset(self.state, world_mask=self._solver_mask, flags=0)
        wp.launch(
            _write_reset_joints,
            dim=(self.num_envs, self.coords_per_world),
            inputs=[
                self.reset_mask,
                self.reset_joint_q,
                self.reset_target_q,
                self.coords_per_world,
                self.dofs_per_world,
            ],
            outputs=[self.state.joint_q, self.state.joint_qd, self.control.joint_target_q, self.overflow_count,
                     self.iteration_limit_count],
            device=self.device,
        )
        newton.eval_fk(self.model, self.state.joint_q, self.state.joint_qd, self.state, mask=self._articulation_mask)

    def home_joint_q(self) -> np.ndarray:
        """Joint coordinates of the nominal episode start, shape (coords_per_world,).

        Giver arm at ``giver_home_q`` with its hand closed, receiver at ``receiver_start_q`` with its
        hand open, and the object placed rigidly in the giver's palm.
        """
        cfg = self.scene_cfg
        q = self.model.joint_q.numpy()[: self.coords_per_world].copy()
        q[self.giver.arm_coords] = cfg.giver_home_q
        q[self.receiver.arm_coords] = cfg.receiver_start_q
        obj_cfg = self.object_cfg
        for layout, angles in ((self.giver, obj_cfg.giver_hand_q), (self.receiver, cfg.receiver_hand_open_q)):
            q[layout.hand_coords] = [angles.get(name, 0.0) for name in HAND_JOINTS]
        palm = self._palm_pose_at(q, self.giver.palm_body)
        obj = palm * wp.transform(wp.vec3(*obj_cfg.pos_in_giver_palm), wp.quat(*obj_cfg.quat_in_giver_palm))
        q[self.object_coords] = [*obj.p, *obj.q]
        return q

    def home_target_q(self, home_q: np.ndarray) -> np.ndarray:
        """Joint targets for :meth:`home_joint_q`: every joint holds, the giver hand grips the object."""
        target = home_q.copy()
        grip = self.object_cfg.giver_hand_target
        target[self.giver.hand_coords] = [grip.get(name, 0.0) for name in HAND_JOINTS]
        return target

    def _palm_pose_at(self, q: np.ndarray, palm_body: int) -> wp.transform:
        """World pose of a world-0 palm for joint coordinates ``q`` (one forward-kinematics pass)."""
        state = self.model.state()
        joint_q = self.model.joint_q.numpy()
        joint_q[: self.coords_per_world] = q
        joint_q = wp.array(joint_q, dtype=wp.float32, device=self.device)
        newton.eval_fk(self.model, joint_q, self.model.joint_qd, state)
        return wp.transform(*state.body_q.numpy()[palm_body])

    # ------------------------------------------------------------------ views
    def torch_views(self) -> dict:
        """Zero-copy torch views of the state, control and contact buffers, leading dim ``num_envs``."""
        import torch  # noqa: F401  (wp.to_torch needs it)

        n = self.num_envs
        t = wp.to_torch
        return {
            "body_q": t(self.state.body_q).view(n, self.bodies_per_world, 7),
            "body_qd": t(self.state.body_qd).view(n, self.bodies_per_world, 6),
            "joint_q": t(self.state.joint_q).view(n, self.coords_per_world),
            "joint_qd": t(self.state.joint_qd).view(n, self.dofs_per_world),
            "joint_target_q": t(self.control.joint_target_q).view(n, self.coords_per_world),
            "receiver_sensor_force": t(self.receiver_sensor_force),
            "giver_object_force": t(self.giver_object_force),
            "object_ground_force": t(self.object_ground_force),
            "receiver_ground_force": t(self.receiver_ground_force),
            "receiver_giver_force": t(self.receiver_giver_force),
            "overflow_count": t(self.overflow_count),
            "iteration_limit_count": t(self.iteration_limit_count),
        }


@wp.kernel
def _expand_reset_mask(
    world_mask: wp.array(dtype=wp.bool),
    articulations_per_world: int,
    # outputs
    solver_mask: wp.array(dtype=wp.bool),
    articulation_mask: wp.array(dtype=wp.bool),
):
    w = wp.tid()
    solver_mask[w] = world_mask[w]
    for a in range(articulations_per_world):
        articulation_mask[w * articulations_per_world + a] = world_mask[w]


@wp.kernel
def _write_reset_joints(
    world_mask: wp.array(dtype=wp.bool),
    reset_joint_q: wp.array(dtype=wp.float32),
    reset_target_q: wp.array(dtype=wp.float32),
    coords_per_world: int,
    dofs_per_world: int,
    # outputs
    joint_q: wp.array(dtype=wp.float32),
    joint_qd: wp.array(dtype=wp.float32),
    joint_target_q: wp.array(dtype=wp.float32),
    overflow_count: wp.array(dtype=wp.int32),
    iteration_limit_count: wp.array(dtype=wp.int32),
):
    w, c = wp.tid()
    if not world_mask[w]:
        return
    i = w * coords_per_world + c
    joint_q[i] = reset_joint_q[i]
    joint_target_q[i] = reset_target_q[i]
    if c < dofs_per_world:
        joint_qd[w * dofs_per_world + c] = 0.0
    if c == 0:
        overflow_count[w] = 0
        iteration_limit_count[w] = 0
