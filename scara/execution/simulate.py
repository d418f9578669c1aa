"""A planned motion run in MuJoCo under a digital controller: how well the arm tracks it, whether the motors
saturate, and what it touches.

**The controller** runs at the physics step (:data:`scara.execution.mjcf.TIMESTEP_S`, 1 kHz), one control per
sample of the reference: the feed-forward of our inverse dynamics of the *reference* with the *planned* payload
(:func:`scara.model.rrpr.inverse_dynamics`, computed once for all samples) plus PD on the joint error,
saturated per joint::

    tau_k = clip(ID(q_ref_k, qd_ref_k, qdd_ref_k) + Kp (q_ref_k - q_k) + Kd (qd_ref_k - qd_k), -tau_max, tau_max)

[N m; N for J3]. The plant (:class:`scara.execution.mjcf.Plant`) carries the *actual* payload. At sample ``k``
MuJoCo's position and velocity stages (``mj_step1``: kinematics, collisions) run at the state ``(q_k, qd_k)``,
which is recorded with the tool tip's site and the contacts, then the control is applied and the state advanced
one step (``mj_step2``, semi-implicit Euler). The run starts at ``q_ref[0]`` at rest.

**Default gains** (:func:`default_gains`): each joint a second-order loop of bandwidth
:data:`DEFAULT_BANDWIDTH_HZ` and damping ratio :data:`DEFAULT_DAMPING` on the diagonal of the mass matrix at the
home pose ``q = 0`` (the arm stretched: J1's largest inertia) with the planned payload: ``Kp = M_jj w^2``,
``Kd = 2 zeta w M_jj``. At 1 kHz that is ``w dt = 0.063``, far inside the discrete loop's stability bound
(``Kd dt / M`` and ``Kp dt^2 / M`` below about 2 and 4).

**Contacts**: a contact of an arm geom with an obstacle geom deeper than :data:`CONTACT_DEPTH_TOL_M` (MuJoCo's
``dist < -tol``) counts; shallower ones are rounding of MuJoCo's convex collision (its ``ccd_tolerance`` is 1e-6).
Obstacles are ghosts (:mod:`scara.execution.mjcf`): at every step the plant's model (contacts on) finds the
contacts at the simulated state, and its physics (contacts off) moves on as if there were none. A contact's depth is MuJoCo's, that of the deepest pair of
convex pieces (a link is a box and two cylinders, an obstacle its
:attr:`~scara.geometry.obstacles.Obstacle.convex_parts`): never deeper than the exact penetration of the prisms (:mod:`scara.planning.cell.validity`), and equal to it
(to 1e-5 m, tested) except where the union's shortest way out differs from every piece's.

**Divergence** (:class:`SimulationDivergedError`): a non-finite state, a joint error beyond
:data:`DIVERGED_ERROR` (rad, rad, m, rad; no controller that tracks lets the arm lag that far), both checked at
every sample before its control is applied (so that MuJoCo never sees a huge control and never warns), or a MuJoCo
warning of a bad position, velocity, acceleration or control (MuJoCo then resets the state), checked every
:data:`CHECK_EVERY` samples and at the end, or, under saturation, which keeps an unstable loop bounded, a motor's
saturated control flipping sign at every sample for :data:`CHATTER_SAMPLES` samples (checked after the run). The run stops there; the message says when, why, the gains, and
whether the motors were saturated or the arm in contact before (a lost reference, not unstable gains).

**Speed**: the loop allocates nothing per step (the feed-forward and the gains' reference terms are precomputed,
the control written into ``data.ctrl`` in place); a 10 s run (10 000 steps) takes about 0.25 s on a slow machine.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..model import rrpr
from .mjcf import Plant

#: The default loop bandwidth [Hz] and damping ratio (module docstring).
DEFAULT_BANDWIDTH_HZ = 10.0
DEFAULT_DAMPING = 1.0
#: Contacts shallower than this [m] are not counted (module docstring).
CONTACT_DEPTH_TOL_M = 1e-5
#: Joint errors (rad, rad, m, rad) beyond which a run has diverged (module docstring).
DIVERGED_ERROR = (1.0, 1.0, 0.1, 1.0)
#: How often [samples] the divergence checks run.
CHECK_EVERY = 100
#: A saturated control that flips sign at every one of this many samples in a row is a diverged loop (module
#: docstring): a stable loop's control crosses zero at the motion's own frequencies, far below the sample rate.
CHATTER_SAMPLES = 20


class SimulationDivergedError(ValueError):
    """The simulated arm ran away from the reference (module docstring): one line saying when, and the gains;
    ``saturated``: whether a motor was saturated before (the motion asks more than the motors give, rather than
    gains too high for the step)."""

    def __init__(self, message: str, saturated: bool = False):
        super().__init__(message)
        self.saturated = saturated


def default_gains(robot, payload_kg: float = 0.0, bandwidth_hz: float = DEFAULT_BANDWIDTH_HZ,
                  damping: float = DEFAULT_DAMPING) -> tuple[np.ndarray, np.ndarray]:
    """``(Kp, Kd)`` (4,) each [N m/rad, N m s/rad; N/m, N s/m for J3] (module docstring)."""
    m = np.diag(rrpr.mass_matrix(robot, np.zeros(4), payload_kg))
    w = 2.0 * np.pi * float(bandwidth_hz)
    return m * w**2, 2.0 * float(damping) * w * m


@dataclasses.dataclass(frozen=True)
class SimulationResult:
    """One simulated run, per sample ``k`` (N samples, :attr:`dt_s` apart).

    ``q``, ``qd`` (N, 4): the simulated joint state; ``tau`` (N, 4): the applied (saturated) control;
    ``tau_demand`` (N, 4): the control before saturation; ``tip_xyz_m`` (N, 3): MuJoCo's tool-tip site;
    ``tip_ref_xyz_m`` (N, 3): the reference's tip (:func:`scara.model.rrpr.tip_pose`); ``contact_depth_m`` (N,):
    the deepest counted contact (0: none), ``contact_part`` and ``contact_obstacle`` (N,): its robot part
    (:data:`scara.planning.cell.body.PART_NAMES` index) and obstacle index (-1: none); ``body_xpos_m``
    (N, nbody, 3) MuJoCo's body origins (world first), or None when not recorded.
    """

    t_s: np.ndarray
    q_ref: np.ndarray
    qd_ref: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    tau: np.ndarray
    tau_demand: np.ndarray
    tip_xyz_m: np.ndarray
    tip_ref_xyz_m: np.ndarray
    contact_depth_m: np.ndarray
    contact_part: np.ndarray
    contact_obstacle: np.ndarray
    kp: np.ndarray
    kd: np.ndarray
    torque_max: np.ndarray
    body_xpos_m: np.ndarray | None = None

    @property
    def dt_s(self) -> float:
        return float(self.t_s[1] - self.t_s[0])

    @property
    def joint_error(self) -> np.ndarray:
        """(N, 4) ``q_ref - q`` [rad, rad, m, rad]."""
        return self.q_ref - self.q

    @property
    def max_joint_error(self) -> np.ndarray:
        """(4,) the largest ``|q_ref - q|`` per joint."""
        return np.max(np.abs(self.joint_error), axis=0)

    @property
    def rms_joint_error(self) -> np.ndarray:
        """(4,) the root mean square of ``q_ref - q`` per joint."""
        return np.sqrt(np.mean(self.joint_error**2, axis=0))

    @property
    def tip_error_m(self) -> np.ndarray:
        """(N,) the distance [m] between MuJoCo's tool tip and the reference's."""
        return np.linalg.norm(self.tip_xyz_m - self.tip_ref_xyz_m, axis=1)

    @property
    def max_tip_error_m(self) -> float:
        return float(np.max(self.tip_error_m))

    @property
    def rms_tip_error_m(self) -> float:
        return float(np.sqrt(np.mean(self.tip_error_m**2)))

    @property
    def saturated(self) -> np.ndarray:
        """(N, 4) bool: where the demanded control exceeded the limit."""
        return np.abs(self.tau_demand) > self.torque_max

    @property
    def saturation_time_s(self) -> float:
        """How long [s] any motor was saturated (samples times the step)."""
        return float(np.count_nonzero(self.saturated.any(axis=1)) * self.dt_s)

    @property
    def in_contact(self) -> bool:
        return bool(np.any(self.contact_depth_m > 0))

    @property
    def first_contact_s(self) -> float | None:
        """The first instant [s] of a counted contact, or None."""
        hit = np.flatnonzero(self.contact_depth_m > 0)
        return float(self.t_s[hit[0]]) if len(hit) else None

    @property
    def max_contact_depth_m(self) -> float:
        """The deepest counted contact [m] (0: none)."""
        return float(np.max(self.contact_depth_m))

    @property
    def deepest_contact(self) -> tuple[float, int, int] | None:
        """``(t_s, part, obstacle)`` of the deepest counted contact, or None."""
        if not self.in_contact:
            return None
        k = int(np.argmax(self.contact_depth_m))
        return float(self.t_s[k]), int(self.contact_part[k]), int(self.contact_obstacle[k])


def _per_joint(name: str, value, default) -> np.ndarray:
    if value is None:
        return np.asarray(default, dtype=float)
    a = np.broadcast_to(np.asarray(value, dtype=float), (4,)).copy() if np.ndim(value) == 0 else \
        np.asarray(value, dtype=float)
    if a.shape != (4,) or np.any(np.isnan(a)) or np.any(a < 0):
        raise ValueError(f"{name} must be a number or four numbers >= 0, got {value!r}")
    return a


def _reference(t_s, q_ref, qd_ref, qdd_ref, dt: float):
    t = np.asarray(t_s, dtype=float)
    if t.ndim != 1 or len(t) < 2 or not np.all(np.isfinite(t)):
        raise ValueError(f"t_s must be a 1-D array of at least two finite times, got shape {t.shape}")
    if np.max(np.abs(np.diff(t) - dt)) > 1e-9:
        raise ValueError(f"t_s must be sampled every {dt} s (the plant's step)")
    out = []
    for name, a in (("q_ref", q_ref), ("qd_ref", qd_ref), ("qdd_ref", qdd_ref)):
        a = np.asarray(a, dtype=float)
        if a.shape != (len(t), 4) or not np.all(np.isfinite(a)):
            raise ValueError(f"{name} must be {len(t)} x 4 finite numbers (one row per time), got shape {a.shape}")
        out.append(np.ascontiguousarray(a))
    return t, *out


def simulate(plant: Plant, t_s, q_ref, qd_ref, qdd_ref, *, planned_payload_kg: float | None = None,
             torque_max=None, kp=None, kd=None, diverged_error=DIVERGED_ERROR,
             record_bodies: bool = False) -> SimulationResult:
    """Run the reference ``(q_ref, qd_ref, qdd_ref)`` (N, 4) sampled at ``t_s`` (N,) every plant step through
    ``plant`` (its actual payload) under the controller of the module docstring.

    ``planned_payload_kg``: the payload the feed-forward assumes (default: the plant's); ``torque_max``: the
    saturation [N m; N for J3], a number or four (default: none); ``kp``, ``kd``: the gains, a number or four
    (default: :func:`default_gains` with the planned payload); ``diverged_error``: the joint errors of a
    divergence (module docstring); ``record_bodies``: keep MuJoCo's body origins per sample (for drawing).
    Raises :class:`SimulationDivergedError` on divergence, ValueError naming the argument on bad input.
    """
    import mujoco

    if not isinstance(plant, Plant):
        raise TypeError(f"plant must be a scara.execution.mjcf.Plant, got {type(plant).__name__}")
    m, judge, robot = plant.physics, plant.model, plant.robot
    dt = float(m.opt.timestep)
    t, q_ref, qd_ref, qdd_ref = _reference(t_s, q_ref, qd_ref, qdd_ref, dt)
    planned = plant.payload_kg if planned_payload_kg is None else float(planned_payload_kg)
    if not (np.isfinite(planned) and planned >= 0):
        raise ValueError(f"planned_payload_kg must be a finite number >= 0, got {planned_payload_kg!r}")
    kp0, kd0 = default_gains(robot, planned)
    kp, kd = _per_joint("kp", kp, kp0), _per_joint("kd", kd, kd0)
    tmax = _per_joint("torque_max", torque_max, np.full(4, np.inf))
    bound = _per_joint("diverged_error", diverged_error, DIVERGED_ERROR)

    n = len(t)
    # tau = [ID + Kp q_ref + Kd qd_ref] - (Kp q + Kd qd): the bracket precomputed for every sample.
    ff = rrpr.inverse_dynamics(robot, q_ref, qd_ref, qdd_ref, plant.gravity_mps2, planned)
    u = ff + kp * q_ref + kd * qd_ref
    q_out, qd_out, raw = np.empty((n, 4)), np.empty((n, 4)), np.empty((n, 4))
    tip = np.empty((n, 3))
    depth = np.zeros(n)
    part = np.full(n, -1, dtype=np.int64)
    obstacle = np.full(n, -1, dtype=np.int64)
    xpos = np.empty((n, m.nbody, 3)) if record_bodies else None

    d, dj = mujoco.MjData(m), mujoco.MjData(judge)
    judge_qpos, kinematics, collision = dj.qpos, mujoco.mj_kinematics, mujoco.mj_collision
    d.qpos[:] = q_ref[0]
    d.qvel[:] = 0.0
    qpos, qvel, ctrl = d.qpos, d.qvel, d.ctrl
    site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "tip")
    site_xpos, body_xpos = d.site_xpos, d.xpos
    a, b, e = np.empty(4), np.empty(4), np.empty(4)
    lo, hi = -tmax, tmax
    inv_bound = 1.0 / bound
    warnings = [int(w) for w in (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL,
                                 mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADCTRL)]
    geom_part, geom_obstacle = plant.geom_part, plant.geom_obstacle
    step1, step2 = mujoco.mj_step1, mujoco.mj_step2
    multiply, add, subtract, clip, dot = np.multiply, np.add, np.subtract, np.clip, np.dot
    for k in range(n):
        step1(m, d)
        q_out[k] = qpos
        qd_out[k] = qvel
        tip[k] = site_xpos[site]
        if record_bodies:
            xpos[k] = body_xpos
        judge_qpos[:] = qpos  # the ghost obstacles' contacts at this state (module docstring)
        kinematics(judge, dj)
        collision(judge, dj)
        if dj.ncon:
            _contacts(dj, k, geom_part, geom_obstacle, depth, part, obstacle)
        # The error scaled by its divergence bound: a component beyond 1 (or NaN) is a divergence; the squared
        # norm, one call, screens (a norm <= 1 has every component <= 1).
        subtract(q_ref[k], qpos, out=e)
        multiply(e, inv_bound, out=e)
        if (not dot(e, e) <= 1.0 and not (np.abs(e) <= 1.0).all()) or \
                (k % CHECK_EVERY == 0 and any(d.warning[w].number for w in warnings)):
            _diverged(k, t, q_ref, q_out, qd_out, bound, kp, kd, depth, raw, tmax)
        multiply(kp, qpos, out=a)
        multiply(kd, qvel, out=b)
        add(a, b, out=a)
        row = raw[k]
        subtract(u[k], a, out=row)
        clip(row, lo, hi, out=ctrl)
        step2(m, d)
    if any(d.warning[w].number for w in warnings):
        _diverged(n - 1, t, q_ref, q_out, qd_out, bound, kp, kd, depth, raw, tmax)
    _check_chatter(t, raw, tmax, kp, kd)

    return SimulationResult(
        t_s=t, q_ref=q_ref, qd_ref=qd_ref, q=q_out, qd=qd_out, tau=np.clip(raw, lo, hi), tau_demand=raw,
        tip_xyz_m=tip, tip_ref_xyz_m=rrpr.tip_pose(robot, q_ref, plant.base_xy_m)[:, :3],
        contact_depth_m=depth, contact_part=part, contact_obstacle=obstacle, kp=kp, kd=kd, torque_max=tmax,
        body_xpos_m=xpos)


def _check_chatter(t, demand, tmax, kp, kd) -> None:
    """:class:`SimulationDivergedError` where a motor's demanded control is saturated and flips sign at every
    sample for :data:`CHATTER_SAMPLES` samples in a row: the discrete loop oscillates at the sample rate (gains too
    high for the step), which saturation keeps bounded (module docstring, "Divergence")."""
    flips = (np.sign(demand[1:]) * np.sign(demand[:-1]) < 0) & (np.abs(demand[1:]) > tmax)
    first = []
    for j in range(demand.shape[1]):
        run = np.convolve(flips[:, j].astype(int), np.ones(CHATTER_SAMPLES, dtype=int), mode="valid")
        hit = np.flatnonzero(run == CHATTER_SAMPLES)
        if len(hit):
            first.append((int(hit[0]) + 1, j))
    if first:  # the earliest joint to chatter
        k, j = min(first)
        raise SimulationDivergedError(
            f"the simulation diverged at t = {t[k]:.4g} s: joint {j + 1}'s saturated control flips sign at every "
            f"step for {CHATTER_SAMPLES} steps (the loop oscillates at the sample rate), with kp = {_fmt(kp)}, "
            f"kd = {_fmt(kd)}")


def _contacts(d, k, geom_part, geom_obstacle, depth, part, obstacle) -> None:
    """Record sample ``k``'s deepest counted arm-obstacle contact."""
    con = d.contact
    dist = con.dist
    j = int(np.argmin(dist))
    if dist[j] >= -CONTACT_DEPTH_TOL_M:
        return
    g1, g2 = con.geom[j]
    depth[k] = -float(dist[j])
    part[k] = max(geom_part[g1], geom_part[g2])
    obstacle[k] = max(geom_obstacle[g1], geom_obstacle[g2])


def _fmt(v) -> str:
    return "(" + ", ".join(f"{x:.4g}" for x in v) + ")"


def _diverged(k, t, q_ref, q, qd, bound, kp, kd, depth, demand, tmax) -> None:
    """Raise :class:`SimulationDivergedError` for a divergence found at sample ``k`` (module docstring)."""
    if not (np.isfinite(q[k]).all() and np.isfinite(qd[k]).all()):
        why = "the state is not finite"
    elif np.any(np.abs(q_ref[k] - q[k]) > bound):
        j = int(np.argmax(np.abs(q_ref[k] - q[k]) / bound))
        unit = "m" if j == 2 else "rad"
        why = f"joint {j + 1} error {abs(q_ref[k, j] - q[k, j]):.3g} {unit} > {bound[j]:.3g} {unit}"
    else:
        why = "MuJoCo warned of a bad state (it resets the simulation then)"
    notes = []
    if np.any(depth[:k + 1] > 0):
        notes.append("the arm was in contact with an obstacle")
    saturated = np.count_nonzero(np.any(np.abs(demand[:k]) > tmax, axis=1))
    if saturated:
        notes.append(f"the motors were saturated for {saturated * (t[1] - t[0]):.4g} s")
    note = f" ({'; '.join(notes)})" if notes else ""
    raise SimulationDivergedError(f"the simulation diverged at t = {t[k]:.4g} s: {why}{note}, with kp = {_fmt(kp)}, "
                                  f"kd = {_fmt(kd)}", saturated=bool(saturated))
