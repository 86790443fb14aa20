"""A described pair as a plant on MuJoCo: the arms and the object integrated by MuJoCo, the loop
closed by a weld. Pure (no ROS).

Built from the same reduced URDF as every other model (sim/mujoco/pair_mujoco.py: geometry
stripped, tips as sites, the object a body on the first tip's parent, the reduction's gravity,
contacts off). The loop: a site at the grasp frame (on the first tip's body, placed as the
model's grasp frame is) welded to the second tip's site, MuJoCo's soft equality. The engine's
numerics are NAO's plant's, from the one file (config/mujoco.yaml: the substep, the integrator,
the solver, the weld's solref and solimp). The description's armature is inertia, as in
Pinocchio's model (rnea adds it), so it is always there; with ``losses`` the URDF's ``<dynamics
damping friction>`` (as MuJoCo reads them) act too, which the controller knows only through
its feed-forward; without, none. The joint limits are not walls here: they are the planner's.

A step of dt is cut into equal substeps of at most ``timestep``, the motor torques held over
them (zero-order hold), applied on the actuated joints as generalized forces. With ``peak`` the
motors are the driver's (sim/plant.motor_torque: the clamp, the faults); the closure's warning
and failure levels are NAO's MuJoCo plant's (config/mujoco.yaml).
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np
import pinocchio as pin

from nao_coop_dynamics.model.pair_internal_wrench import object_inertia
from nao_coop_dynamics.sim.faults import MotorFault
from nao_coop_dynamics.sim.mujoco.mujoco_config import MujocoSettings
from nao_coop_dynamics.sim.mujoco.mujoco_model import INTEGRATORS, SOLVERS
from nao_coop_dynamics.sim.mujoco.pair_mujoco import TIP_SITES, joint_addresses, pair_spec, parent_body, quaternion
from nao_coop_dynamics.sim.plant import PlantStep, damping_torque, motor_torque
from nao_coop_kinematics.model.arm_pair import ArmPair

GRASP_SITE = "grasp"


class PairMujocoPlant:
    """The plant of ``pair`` holding the object of ``model`` (a grasp of the pair: its own, or a
    study case's; see the module docstring)."""

    engine = "mujoco"

    def __init__(
        self,
        pair: ArmPair,
        model: pin.Model,
        actuated: Sequence[int],
        settings: MujocoSettings,
        losses: bool = False,
        peak: np.ndarray | None = None,
        faults: Sequence[MotorFault] = (),
    ):
        """peak: each motor's peak torque [N m] (None: unclamped); faults: motor faults to inject."""
        self.pair, self.settings = pair, settings
        self.closure_warn, self.closure_fail = settings.closure_warn, settings.closure_fail
        self.peak = np.full(pair.n, np.inf) if peak is None else np.asarray(peak, dtype=float)
        self.faults = tuple(faults)
        joint_frame = pin.SE3.Identity()  # the object's inertia is in the first tip's joint frame, the body's
        spec = pair_spec(pair, (object_inertia(pair, model), joint_frame))
        grasp = model.frames[pair.grasp_frame].placement  # this model's grasp, in the first tip's joint frame
        site = parent_body(spec, pair, pair.tip_frames[0]).add_site()
        site.name, site.pos, site.quat = GRASP_SITE, grasp.translation, quaternion(grasp.rotation)
        weld = spec.add_equality()
        weld.type, weld.objtype = mujoco.mjtEq.mjEQ_WELD, mujoco.mjtObj.mjOBJ_SITE
        weld.name1, weld.name2 = GRASP_SITE, TIP_SITES[1]
        weld.solref, weld.solimp = settings.weld_solref, settings.weld_solimp
        option = spec.option
        option.integrator, option.solver = INTEGRATORS[settings.integrator], SOLVERS[settings.solver]
        option.iterations, option.tolerance = settings.iterations, settings.tolerance
        self.model = spec.compile()
        self.model.opt.gravity[:] = pair.reduced.gravity
        self.model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
        self.qpos, self.dofs = joint_addresses(self.model, pair)
        for name, dof in zip(pair.joint_names, self.dofs):
            self.model.dof_armature[dof] = pair.reduced.armature.get(name, 0.0)
        if not losses:
            self.model.dof_damping[:] = 0.0
            self.model.dof_frictionloss[:] = 0.0
        self.model.jnt_limited[:] = 0  # the limits are the planner's and the driver's, not a wall here
        self.data = mujoco.MjData(self.model)
        self.live = np.zeros(pair.n, dtype=bool)
        self.set_scheme(actuated)
        self.t = 0.0

    @property
    def q(self) -> np.ndarray:
        return self.data.qpos[self.qpos].copy()

    @property
    def qd(self) -> np.ndarray:
        return self.data.qvel[self.dofs].copy()

    def set_state(self, q: np.ndarray, qd: np.ndarray) -> None:
        """The joints at (q, qd), description order (a closed state: the weld is then at rest)."""
        self.data.qpos[self.qpos], self.data.qvel[self.dofs] = q, qd
        self.data.qacc_warmstart[:] = 0.0
        mujoco.mj_forward(self.model, self.data)

    def set_scheme(self, actuated: Sequence[int]) -> None:
        self.live = np.zeros(self.pair.n, dtype=bool)
        self.live[list(actuated)] = True

    def residual(self) -> float:
        """The loop's closure residual (norm of log6 between the welded frames, m and rad)."""
        mujoco.mj_kinematics(self.model, self.data)
        a, b = (self.data.site(name) for name in (GRASP_SITE, TIP_SITES[1]))
        grasp = pin.SE3(a.xmat.reshape(3, 3).copy(), a.xpos.copy())
        second = pin.SE3(b.xmat.reshape(3, 3).copy(), b.xpos.copy())
        return float(np.linalg.norm(pin.log6(grasp.actInv(second)).vector))

    def step(self, tau: np.ndarray, dt: float) -> PlantStep:
        """Integrate dt under the motor torques ``tau`` (N values; the passive joints' are ignored)."""
        applied = motor_torque(tau, self.live, self.peak, self.t, self.faults)
        return self._integrate(dt, self.settings.timestep, lambda: applied)

    def step_free(self, dt: float, damping: float, max_substep: float) -> PlantStep:
        """Advance dt with no command: every motor applies -damping qd, updated at each substep."""
        t = self.t

        control = lambda: damping_torque(damping, self.data.qvel[self.dofs], self.faults, t)  # noqa: E731
        return self._integrate(dt, min(self.settings.timestep, max_substep), control)

    def _integrate(self, dt: float, substep: float, control) -> PlantStep:
        if not dt > 0:
            raise ValueError(f"dt must be positive, got {dt}")
        substeps = int(np.ceil(dt / substep - 1e-9))
        self.model.opt.timestep = dt / substeps
        unstable = self.data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number
        for _ in range(substeps):
            applied = control()
            self.data.qfrc_applied[:] = 0.0
            self.data.qfrc_applied[self.dofs] = applied
            mujoco.mj_step(self.model, self.data)
        self.t += dt
        diverged = self.data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number != unstable
        return PlantStep(q=self.q, qd=self.qd, tau=applied, residual=np.inf if diverged else self.residual())
