"""The four-axis SCARA and its cell as a MuJoCo model (MJCF), for a physics simulator to judge planned motions.

**Bodies** (:func:`mjcf_text`) are the rigid bodies of :mod:`scara.model.rrpr`
in the layout of :func:`scara.model.urdf.urdf_text`: the chain
``world -j1-> link1 -j2-> link2 -j3-> shaft -j4-> tool``, ``j1``, ``j2``,
``j4`` hinges about ``+z`` and ``j3`` a slide along ``-z`` (a positive ``d3``
moves the shaft down), at the robot's base ``scenario.arm.base_xy_m`` in the
map frame, heights up from the mounting face. Link ``i``'s mass sits at
``com_m`` along the link, mid-slab, with ``izz = inertia_kgm2``; the shaft's on
the hand axis with no turning inertia; the tool body carries the tool and the
payload (a point at the tool tip) with ``izz = roll_inertia_kgm2 + m_t r_t^2 /
2``. Every axis is vertical, so ``ixx``, ``iyy`` never enter; they are
``izz / 2`` (a flat disc's). MuJoCo refuses a moving body without inertia, so
every principal inertia is at least :data:`TINY_INERTIA_KGM2` (the paper
robot's links are point masses, its shaft has none): it adds at most
``4 TINY_INERTIA_KGM2 |qdd|`` to a torque, 4e-10 N m at 100 rad/s^2. There is
no joint damping, armature or friction. The joint ranges are the robot's
limits (the judge's model keeps them; the simulated physics has them off,
"Obstacles are ghosts" below); an inverse-dynamics check disables
constraints. A site ``tip`` marks the tool
tip. One ``motor`` actuator per joint, gear 1, control unlimited: the
controller (:mod:`scara.execution.simulate`) saturates. The integrator is
MuJoCo's semi-implicit Euler at :data:`TIMESTEP_S`, so that one physics step
is one period of a digital controller.

**Collision geometry** is the parts of :mod:`scara.planning.cell.body`, each a
vertical prism: a link the capsule of its radius swept over its slab (a box
between two cylinders on its joint axes), the shaft and the tool cylinders,
the base column a cylinder. Obstacles are geoms on the world body, footprint
times height range (:meth:`scara.world.scenario.Scenario.z_range_m`), built
from their exact convex pieces
(:attr:`scara.geometry.obstacles.Obstacle.convex_parts`): a disc a cylinder, a
box a rotated box, a convex polygon a convex mesh prism. An obstacle as tall
as the cell spans from the table (``scenario.cell.table_z_m``; 0 for a plane
map) to :data:`TALL_MARGIN_M` above the highest part of the robot (the
column, the links, the shaft's top at ``d3 = 0``).

**Plane maps** (``plane=True``; the paper's circles and squares): the planar
arm, as the plane planners see it, in one horizontal slab ``|z| <=
PLANE_SLAB_HALF_M``: each link the capsule of radius ``max(link_radius_m,
PLANE_RADIUS_FLOOR_M)`` (the scenario's; MuJoCo needs a solid, and a plane map
of segments has radius 0) over that slab, the obstacles' footprints over
twice its height, so that the shallowest way out of an obstacle is always in
the plane; no column, shaft or tool geoms (the plane planners check the links,
or only the hand point: a contact of a link reports what a link touches). The
bodies and their dynamics are those of the cell.

**Filtering**: arm geoms have ``contype = 1, conaffinity = 0``, obstacles
``contype = 0, conaffinity = 1``, the column ``0, 0``: an arm geom collides
with obstacle geoms only, never with another arm geom or the column (the
parts are stacked and nested along the vertical, :mod:`scara.planning.cell.body`).
**Obstacles are ghosts** in a simulation: the plant's ``physics`` model is the
same model with MuJoCo's contacts disabled (and its joint limits: the planners
keep the joints within the robot's, and a plane map's joint space is a torus,
whose paths may wrap past +-180 deg where the paper's arm has no limit), and its
``model`` (contacts on)
only finds them, at the simulated state of every step
(:func:`scara.execution.simulate.simulate`). The judge then measures where and
how deep the motion, as tracked, touches an obstacle, without the touch
changing the motion: a hand-space plan, whose links the planner never
checked, is reported for each contact along its whole run instead of being
stopped at the first.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..model.robot import Robot
from ..model.rrpr import roll_body_inertia_kgm2
from ..planning.cell.body import PART_NAMES

#: The physics step and the controller's period [s].
TIMESTEP_S = 1e-3
#: The least principal inertia of a moving body [kg m^2] (module docstring): MuJoCo needs a positive one.
TINY_INERTIA_KGM2 = 1e-12
#: The least mass [kg] of the tool body (a tool of no mass, no payload): MuJoCo refuses a moving body without one.
TINY_MASS_KG = 1e-12
#: How far above the robot's highest part an obstacle as tall as the cell reaches [m].
TALL_MARGIN_M = 0.1
#: A plane map's slab: the links span ``|z| <= PLANE_SLAB_HALF_M`` [m], obstacles twice that.
PLANE_SLAB_HALF_M = 0.5
#: The least link radius [m] of a plane map's links (a map of segments has radius 0; MuJoCo needs a solid).
PLANE_RADIUS_FLOOR_M = 1e-3
#: The collision bits: arm geoms (type), obstacle geoms (affinity).
_ARM = 'contype="1" conaffinity="0"'
_OBSTACLE = 'contype="0" conaffinity="1"'
_NONE = 'contype="0" conaffinity="0"'


def _f(x) -> str:
    return repr(float(x))


def _v(*xs) -> str:
    return " ".join(_f(x) for x in xs)


@dataclasses.dataclass(frozen=True)
class GeomInfo:
    """What each generated geom stands for: its name, the robot part (index in
    :data:`scara.planning.cell.body.PART_NAMES`, -1 for none) and the obstacle (index in ``scenario.obstacles``,
    -1 for none)."""

    name: str
    part: int
    obstacle: int


def _check(robot, scenario, gravity_mps2, payload_kg):
    if not isinstance(robot, Robot):
        raise TypeError(f"robot must be a scara.model.robot.Robot, got {type(robot).__name__}")
    g = np.asarray(gravity_mps2, dtype=float)
    if g.shape != (3,) or not np.all(np.isfinite(g)):
        raise ValueError(f"gravity_mps2 must be three finite numbers (x, y, z), got {gravity_mps2!r}")
    p = float(payload_kg)
    if not (math.isfinite(p) and p >= 0.0):
        raise ValueError(f"payload_kg must be a finite number >= 0, got {payload_kg!r}")
    if scenario is not None and scenario.moving:
        raise ValueError(f"scenario {scenario.name!r} has moving obstacles; the simulator takes fixed ones only")
    return g, p


def _inertial(mass_kg, com, izz) -> str:
    izz = max(float(izz), TINY_INERTIA_KGM2)
    half = max(0.5 * izz, TINY_INERTIA_KGM2)
    return f'<inertial pos="{_v(*com)}" mass="{_f(mass_kg)}" diaginertia="{_v(half, half, izz)}"/>'


class _Writer:
    def __init__(self):
        self.lines: list[str] = []
        self.geoms: list[GeomInfo] = []
        self.meshes: list[str] = []

    def geom(self, name, part, obstacle, bits, body: str) -> None:
        self.geoms.append(GeomInfo(name, part, obstacle))
        self.lines.append(f'<geom name="{name}" {bits} {body}/>')


def _link_geoms(w: _Writer, part: int, length_m: float, radius_m: float, z_lo: float, z_hi: float) -> None:
    """A link's capsule prism in its body frame: a box between two cylinders, over ``[z_lo, z_hi]``."""
    zc, hh = 0.5 * (z_lo + z_hi), 0.5 * (z_hi - z_lo)
    tag = f"link{part + 1}"
    w.geom(f"{tag}_box", part, -1, _ARM, f'type="box" pos="{_v(0.5 * length_m, 0, zc)}" '
                                          f'size="{_v(0.5 * length_m, radius_m, hh)}"')
    w.geom(f"{tag}_root", part, -1, _ARM, f'type="cylinder" pos="{_v(0, 0, zc)}" size="{_v(radius_m, hh)}"')
    w.geom(f"{tag}_end", part, -1, _ARM, f'type="cylinder" pos="{_v(length_m, 0, zc)}" size="{_v(radius_m, hh)}"')


def _obstacle_geoms(w: _Writer, i: int, ob, z_lo: float, z_hi: float) -> None:
    """Obstacle ``i``'s convex pieces as world geoms over ``[z_lo, z_hi]``."""
    parts = ob.convex_parts
    zc, hh = 0.5 * (z_lo + z_hi), 0.5 * (z_hi - z_lo)
    k = 0
    for (cx, cy), r in parts.discs:
        w.geom(f"obstacle{i}_{k}", -1, i, _OBSTACLE, f'type="cylinder" pos="{_v(cx, cy, zc)}" size="{_v(r, hh)}"')
        k += 1
    for (cx, cy), (hx, hy), rot in parts.boxes:
        w.geom(f"obstacle{i}_{k}", -1, i, _OBSTACLE,
               f'type="box" pos="{_v(cx, cy, zc)}" size="{_v(hx, hy, hh)}" euler="{_v(0, 0, rot)}"')
        k += 1
    for poly in parts.polygons:
        name = f"obstacle{i}_{k}"
        centre = np.mean(poly, axis=0)
        rel = np.asarray(poly, dtype=float) - centre
        verts = [c for x, y in rel for c in (x, y, -hh)] + [c for x, y in rel for c in (x, y, hh)]
        w.meshes.append(f'<mesh name="{name}_mesh" vertex="{_v(*verts)}"/>')
        w.geom(name, -1, i, _OBSTACLE,
               f'type="mesh" mesh="{name}_mesh" pos="{_v(centre[0], centre[1], zc)}"')
        k += 1


def _top_m(robot: Robot) -> float:
    """The highest point of the robot [m]: the column, the links, the shaft's top at ``d3 = 0``."""
    return max(robot.column_top_m, robot.link1.z_top_m, robot.link2.z_top_m, robot.flange_z_m + robot.shaft_length_m)


def build(robot: Robot, scenario=None, *, gravity_mps2, payload_kg: float = 0.0,
          plane: bool = False) -> tuple[str, tuple[GeomInfo, ...]]:
    """The MJCF text (module docstring) and what each of its geoms stands for (:class:`GeomInfo`, in model order).

    ``scenario``: a :class:`scara.world.scenario.Scenario` (its base, obstacles, heights, table; None: the robot
    alone at the origin); ``gravity_mps2``: the gravity vector [m/s^2] in the base frame
    (:data:`scara.model.rrpr.GRAVITY_DOWN_MPS2` or :func:`scara.model.rrpr.paper_gravity_mps2`); ``payload_kg``: a
    point mass at the tool tip; ``plane``: the plane map's arm (module docstring). A scenario with moving obstacles
    is refused (ValueError).
    """
    g, payload = _check(robot, scenario, gravity_mps2, payload_kg)
    l1, l2, tool = robot.link1, robot.link2, robot.tool
    base = (0.0, 0.0) if scenario is None else tuple(float(v) for v in scenario.arm.base_xy_m)
    w = _Writer()
    lines = w.lines

    # World: the column and the obstacles.
    lines.append("<worldbody>")
    if not plane:
        w.geom("column", PART_NAMES.index("column"), -1, _NONE,
               f'type="cylinder" pos="{_v(base[0], base[1], 0.5 * robot.column_top_m)}" '
               f'size="{_v(robot.column_radius_m, 0.5 * robot.column_top_m)}"')
    if scenario is not None:
        if plane:
            lo_default, hi_default = -2 * PLANE_SLAB_HALF_M, 2 * PLANE_SLAB_HALF_M
        else:
            lo_default = 0.0 if scenario.cell is None else float(scenario.cell.table_z_m)
            hi_default = _top_m(robot) + TALL_MARGIN_M
        for i, ob in enumerate(scenario.obstacles):
            z_lo, z_hi = (lo_default, hi_default) if plane else scenario.z_range_m(i)
            z_lo = lo_default if not math.isfinite(z_lo) else z_lo
            z_hi = hi_default if not math.isfinite(z_hi) else z_hi
            _obstacle_geoms(w, i, ob, float(z_lo), float(z_hi))

    # The chain.
    h1, h2 = l1.z_top_m - l1.z_bottom_m, l2.z_top_m - l2.z_bottom_m
    (lo1, hi1), (lo2, hi2), (lo3, hi3), (lo4, hi4) = robot.limits
    lines.append(f'<body name="link1" pos="{_v(base[0], base[1], l1.z_bottom_m)}">')
    lines.append(f'<joint name="j1" type="hinge" axis="0 0 1" range="{_v(lo1, hi1)}"/>')
    lines.append(_inertial(l1.mass_kg, (l1.com_m, 0.0, 0.5 * h1), l1.inertia_kgm2))
    if plane:
        radius = max(0.0 if scenario is None else float(scenario.link_radius_m), PLANE_RADIUS_FLOOR_M)
        _link_geoms(w, 0, l1.length_m, radius, -l1.z_bottom_m - PLANE_SLAB_HALF_M, -l1.z_bottom_m + PLANE_SLAB_HALF_M)
    else:
        _link_geoms(w, 0, l1.length_m, l1.radius_m, 0.0, h1)
    lines.append(f'<body name="link2" pos="{_v(l1.length_m, 0.0, l2.z_bottom_m - l1.z_bottom_m)}">')
    lines.append(f'<joint name="j2" type="hinge" axis="0 0 1" range="{_v(lo2, hi2)}"/>')
    lines.append(_inertial(l2.mass_kg, (l2.com_m, 0.0, 0.5 * h2), l2.inertia_kgm2))
    if plane:
        _link_geoms(w, 1, l2.length_m, radius, -l2.z_bottom_m - PLANE_SLAB_HALF_M, -l2.z_bottom_m + PLANE_SLAB_HALF_M)
    else:
        _link_geoms(w, 1, l2.length_m, l2.radius_m, 0.0, h2)
    lines.append(f'<body name="shaft" pos="{_v(l2.length_m, 0.0, robot.flange_z_m - l2.z_bottom_m)}">')
    lines.append(f'<joint name="j3" type="slide" axis="0 0 -1" range="{_v(lo3, hi3)}"/>')
    lines.append(_inertial(robot.shaft_mass_kg, (0.0, 0.0, 0.5 * robot.shaft_length_m), 0.0))
    if not plane:
        w.geom("shaft", PART_NAMES.index("shaft"), -1, _ARM,
               f'type="cylinder" pos="{_v(0, 0, 0.5 * robot.shaft_length_m)}" '
               f'size="{_v(robot.shaft_radius_m, 0.5 * robot.shaft_length_m)}"')
    tool_mass = tool.mass_kg + payload
    tool_com_z = 0.0 if tool_mass == 0.0 else -(0.5 * tool.mass_kg + payload) * tool.length_m / tool_mass
    lines.append('<body name="tool" pos="0 0 0">')
    lines.append(f'<joint name="j4" type="hinge" axis="0 0 1" range="{_v(lo4, hi4)}"/>')
    lines.append(_inertial(max(tool_mass, TINY_MASS_KG), (0.0, 0.0, tool_com_z), roll_body_inertia_kgm2(robot)))
    if not plane:
        w.geom("tool", PART_NAMES.index("tool"), -1, _ARM,
               f'type="cylinder" pos="{_v(0, 0, -0.5 * tool.length_m)}" '
               f'size="{_v(tool.radius_m, 0.5 * tool.length_m)}"')
    lines.append(f'<site name="tip" pos="{_v(0, 0, -tool.length_m)}" size="0.005"/>')
    lines.append("</body></body></body></body>")
    lines.append("</worldbody>")

    head = [f'<mujoco model="scara_{robot.name}">',
            '<compiler angle="radian" autolimits="true" inertiafromgeom="false"/>',
            f'<option timestep="{_f(TIMESTEP_S)}" gravity="{_v(*g)}" integrator="Euler"/>']
    if w.meshes:
        head += ["<asset>", *w.meshes, "</asset>"]
    tail = ["<actuator>", *(f'<motor name="m{k}" joint="j{k}" gear="1" ctrllimited="false"/>' for k in range(1, 5)),
            "</actuator>", "</mujoco>"]
    return "\n".join(head + lines + tail) + "\n", tuple(w.geoms)


def mjcf_text(robot: Robot, scenario=None, *, gravity_mps2, payload_kg: float = 0.0, plane: bool = False) -> str:
    """The MJCF of ``robot`` in ``scenario`` (module docstring; the arguments as :func:`build` has them)."""
    return build(robot, scenario, gravity_mps2=gravity_mps2, payload_kg=payload_kg, plane=plane)[0]


def model(robot: Robot, scenario=None, *, gravity_mps2, payload_kg: float = 0.0, plane: bool = False):
    """The compiled :class:`mujoco.MjModel` of :func:`mjcf_text` (:func:`plant`'s model)."""
    return plant(robot, scenario, gravity_mps2=gravity_mps2, payload_kg=payload_kg, plane=plane).model


@dataclasses.dataclass(frozen=True)
class Plant:
    """A compiled model and what a simulation needs to read it: the robot, gravity [m/s^2] and payload [kg] it was
    built with, its base [m], and per geom (model order) the robot part (:data:`PART_NAMES` index, -1 for none) and
    the obstacle (``scenario.obstacles`` index, -1 for none). ``physics`` is ``model`` with contacts disabled
    (module docstring, "Obstacles are ghosts")."""

    model: object
    physics: object
    robot: Robot
    gravity_mps2: tuple[float, float, float]
    payload_kg: float
    plane: bool
    base_xy_m: tuple[float, float]
    geom_part: np.ndarray
    geom_obstacle: np.ndarray

    @property
    def part_names(self) -> tuple[str, ...]:
        return PART_NAMES


def plant(robot: Robot, scenario=None, *, gravity_mps2, payload_kg: float = 0.0, plane: bool = False) -> Plant:
    """The :class:`Plant` of :func:`build`'s model (the arguments as :func:`build` has them)."""
    import mujoco

    text, geoms = build(robot, scenario, gravity_mps2=gravity_mps2, payload_kg=payload_kg, plane=plane)
    m = mujoco.MjModel.from_xml_string(text)
    part = np.full(m.ngeom, -1, dtype=np.int64)
    obstacle = np.full(m.ngeom, -1, dtype=np.int64)
    for info in geoms:
        gid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, info.name)
        part[gid], obstacle[gid] = info.part, info.obstacle
    base = (0.0, 0.0) if scenario is None else tuple(float(v) for v in scenario.arm.base_xy_m)
    physics = mujoco.MjModel.from_xml_string(text)
    physics.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT) | int(mujoco.mjtDisableBit.mjDSBL_LIMIT)
    return Plant(model=m, physics=physics, robot=robot, gravity_mps2=tuple(float(v) for v in gravity_mps2),
                 payload_kg=float(payload_kg), plane=bool(plane), base_xy_m=base, geom_part=part,
                 geom_obstacle=obstacle)


def mujoco_inverse_dynamics(robot: Robot, q, qd, qdd, *, gravity_mps2, payload_kg: float = 0.0) -> np.ndarray:
    """MuJoCo's own inverse dynamics (``mj_inverse``) of :func:`model` at the states ``q``, ``qd``, ``qdd``
    (N, 4) [rad, rad, m, rad and their rates], constraints disabled: (N, 4) [N m, N m, N, N m], to set beside
    :func:`scara.model.rrpr.inverse_dynamics`."""
    import mujoco

    m = model(robot, gravity_mps2=gravity_mps2, payload_kg=payload_kg)
    m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
    d = mujoco.MjData(m)
    q, qd, qdd = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (q, qd, qdd))
    out = np.empty_like(q)
    for i in range(len(q)):
        d.qpos[:], d.qvel[:], d.qacc[:] = q[i], qd[i], qdd[i]
        mujoco.mj_inverse(m, d)
        out[i] = d.qfrc_inverse
    return out
