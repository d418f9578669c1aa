"""A four-axis SCARA as a URDF, written from a :class:`scara.model.robot.Robot` and read back into one.

**The URDF written** (:func:`urdf_text`): the chain
``base -j1-> link1 -j2-> link2 -j3-> shaft -j4-> tool -tip_joint-> tip``
(``tip_joint`` fixed, ``tip`` a massless frame at the tool tip). The joint
values are exactly ours (:mod:`scara.model.robot`):

* ``j1`` revolute about ``+z`` on the base axis, at the height of link 1's
  slab bottom, ``q1 = 0`` with link 1 along the base's ``+x``;
* ``j2`` revolute about ``+z`` at ``(l1, 0)`` in link 1's frame, at link 2's
  slab bottom, ``q2`` from link 1;
* ``j3`` prismatic along ``(0, 0, -1)`` at ``(l2, 0)`` in link 2's frame, at
  the flange's height with the shaft at the top of its stroke, so that a
  positive ``d3`` moves the shaft down; limits ``[0, stroke_m]``;
* ``j4`` revolute about ``+z`` at the flange: the tool roll ``q4``.

Limits, velocity and effort limits are the robot's ``limits``, ``speed_max``
and ``torque_max`` (N m; N for J3). On reading, a missing or non-positive
``effort`` takes the paper robot's figure, named in ``estimates``.

**Inertials** are the rigid bodies of :mod:`scara.model.rrpr`: link ``i``'s
mass at ``com_m`` along the link, mid-slab, with ``izz = inertia_kgm2``; the
shaft's mass on the hand axis with no inertia (its turning inertia is part of
``roll_inertia_kgm2``); the tool body's mass (the tool, plus ``payload_kg`` at
the tip if given) on the hand axis with
``izz = roll_inertia_kgm2 + m_t r_t^2 / 2``. Every joint axis is vertical, so
``ixx`` and ``iyy`` never enter the dynamics; they are written as ``izz / 2``
(a flat disc's, which keeps the tensor physical).

**Collision and visual geometry**, the bodies of :mod:`scara.model.robot`
exactly (no approximation): cylinders for the column, the shaft and the tool;
each link's capsule swept over its slab is a box (``length x 2 radius x
thickness``) between two cylinders of the link's radius on its joint axes.

**Figures URDF has no place for** (description, source, payloads, the largest
accelerations, the published cycle, the estimates' names) go in one
``<scara .../>`` element, which URDF readers ignore and :func:`robot_from_urdf`
reads back, so that robot -> URDF -> robot is the identity.

**Reading** (:func:`robot_from_urdf`) accepts any URDF whose movable joints
form one chain ``revolute, revolute, prismatic, revolute`` (``continuous``
counts as revolute), every axis vertical, J1 and J2 about ``+z`` with the arm
stretched along the root's ``+x`` at zero, and J4 on J3's axis; fixed joints
merge their links into the moving body above them. J3 may point up or down:
``d3`` is counted down from the top of its limits. Heights are the root link's
``z``. Lengths come from the joint origins; masses, centres and inertias from
the inertials (the shaft body's own ``izz`` turns with link 2 and is added to
link 2's inertia, which leaves the dynamics unchanged); radii, slabs and lengths
from the vertical cylinders and boxes of the collision geometry. What a URDF
does not give takes :data:`scara.model.robot.PAPER_ROBOT`'s figure and is named
in ``estimates``. Anything else is a :class:`scara.model.robot.RobotError`
of one line naming the file and what differs.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import xml.etree.ElementTree as ElementTree
from xml.sax.saxutils import quoteattr

import numpy as np

from .robot import PAPER_ROBOT, LinkBody, Robot, RobotError, Tool
from .rrpr import roll_body_inertia_kgm2

#: Tolerance [m, or a unit vector's components] on "vertical", "on the axis" and "along +x" when reading.
GEOMETRY_TOL = 1e-9

_ORDINALS = ("first", "second", "third", "fourth")
_KINDS = ("revolute", "revolute", "prismatic", "revolute")


def _f(x) -> str:
    """A float as the shortest text that reads back to the same float."""
    return repr(float(x))


def _inertial(mass_kg: float, com_xyz, izz: float) -> str:
    half = _f(0.5 * izz)
    return (f'    <inertial>\n      <origin xyz="{" ".join(_f(c) for c in com_xyz)}" rpy="0 0 0"/>\n'
            f'      <mass value="{_f(mass_kg)}"/>\n'
            f'      <inertia ixx="{half}" ixy="0" ixz="0" iyy="{half}" iyz="0" izz="{_f(izz)}"/>\n'
            f'    </inertial>\n')


def _shape(xyz, geometry: str) -> str:
    origin = f'<origin xyz="{" ".join(_f(c) for c in xyz)}" rpy="0 0 0"/>'
    return (f'    <visual>{origin}<geometry>{geometry}</geometry></visual>\n'
            f'    <collision>{origin}<geometry>{geometry}</geometry></collision>\n')


def _cylinder(radius_m: float, length_m: float) -> str:
    return f'<cylinder radius="{_f(radius_m)}" length="{_f(length_m)}"/>'


def _link_shapes(link: LinkBody) -> str:
    h = link.z_top_m - link.z_bottom_m
    box = f'<box size="{_f(link.length_m)} {_f(2.0 * link.radius_m)} {_f(h)}"/>'
    return (_shape((0.5 * link.length_m, 0.0, 0.5 * h), box)
            + _shape((0.0, 0.0, 0.5 * h), _cylinder(link.radius_m, h))
            + _shape((link.length_m, 0.0, 0.5 * h), _cylinder(link.radius_m, h)))


def _joint(name: str, kind: str, parent: str, child: str, xyz, axis, limits, speed, effort) -> str:
    return (f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
            f'    <origin xyz="{" ".join(_f(c) for c in xyz)}" rpy="0 0 0"/>\n'
            f'    <axis xyz="{axis}"/>\n'
            f'    <limit lower="{_f(limits[0])}" upper="{_f(limits[1])}" velocity="{_f(speed)}" effort="{_f(effort)}"/>\n'
            f'  </joint>\n')


#: The fields of a :class:`Robot` that the URDF's own elements give; every other field goes in ``<scara>``.
_URDF_FIELDS = frozenset({"name", "link1", "link2", "column_radius_m", "column_top_m", "stroke_m", "flange_z_m",
                          "shaft_radius_m", "shaft_length_m", "shaft_mass_kg", "roll_inertia_kgm2", "tool", "limits",
                          "speed_max", "torque_max"})

#: The figures a URDF without ``<scara>`` lacks, taken from :data:`PAPER_ROBOT` and named in ``estimates``.
_DEFAULTED = ("payload_rated_kg", "payload_max_kg", "accel_max")

#: What ``estimate_notes`` says of a figure this module had to take from :data:`PAPER_ROBOT`.
DEFAULT_NOTE = "not in the URDF: the paper robot's figure"


def _extras(robot: Robot) -> str:
    """The ``<scara>`` element: every field URDF has no place for, each an attribute holding its JSON value."""
    attrs = [f"{f.name}={quoteattr(json.dumps(getattr(robot, f.name)))}"
             for f in dataclasses.fields(robot) if f.name not in _URDF_FIELDS]
    return "  <scara " + " ".join(attrs) + "/>\n"


def urdf_text(robot: Robot, payload_kg: float = 0.0) -> str:
    """The URDF of ``robot`` (module docstring), with ``payload_kg`` [kg] lumped at the tool tip."""
    if not isinstance(robot, Robot):
        raise TypeError(f"robot must be a scara.model.robot.Robot, got {type(robot).__name__}")
    payload = float(payload_kg)
    if not (math.isfinite(payload) and payload >= 0.0):
        raise ValueError(f"payload_kg must be a finite number >= 0, got {payload_kg!r}")
    l1, l2, tool = robot.link1, robot.link2, robot.tool
    h1, h2 = l1.z_top_m - l1.z_bottom_m, l2.z_top_m - l2.z_bottom_m
    tool_mass = tool.mass_kg + payload
    tool_com_z = 0.0 if tool_mass == 0.0 else -(0.5 * tool.mass_kg + payload) * tool.length_m / tool_mass
    parts = [
        '<?xml version="1.0"?>\n',
        f"<robot name={quoteattr(robot.name)}>\n",
        _extras(robot),
        '  <link name="base">\n',
        _shape((0.0, 0.0, 0.5 * robot.column_top_m), _cylinder(robot.column_radius_m, robot.column_top_m)),
        "  </link>\n",
        _joint("j1", "revolute", "base", "link1", (0.0, 0.0, l1.z_bottom_m), "0 0 1", robot.limits[0],
               robot.speed_max[0], robot.torque_max[0]),
        '  <link name="link1">\n', _inertial(l1.mass_kg, (l1.com_m, 0.0, 0.5 * h1), l1.inertia_kgm2),
        _link_shapes(l1), "  </link>\n",
        _joint("j2", "revolute", "link1", "link2", (l1.length_m, 0.0, l2.z_bottom_m - l1.z_bottom_m), "0 0 1",
               robot.limits[1], robot.speed_max[1], robot.torque_max[1]),
        '  <link name="link2">\n', _inertial(l2.mass_kg, (l2.com_m, 0.0, 0.5 * h2), l2.inertia_kgm2),
        _link_shapes(l2), "  </link>\n",
        _joint("j3", "prismatic", "link2", "shaft", (l2.length_m, 0.0, robot.flange_z_m - l2.z_bottom_m), "0 0 -1",
               robot.limits[2], robot.speed_max[2], robot.torque_max[2]),
        '  <link name="shaft">\n', _inertial(robot.shaft_mass_kg, (0.0, 0.0, 0.5 * robot.shaft_length_m), 0.0),
        _shape((0.0, 0.0, 0.5 * robot.shaft_length_m), _cylinder(robot.shaft_radius_m, robot.shaft_length_m)),
        "  </link>\n",
        _joint("j4", "revolute", "shaft", "tool", (0.0, 0.0, 0.0), "0 0 1", robot.limits[3], robot.speed_max[3],
               robot.torque_max[3]),
        '  <link name="tool">\n', _inertial(tool_mass, (0.0, 0.0, tool_com_z), roll_body_inertia_kgm2(robot)),
        _shape((0.0, 0.0, -0.5 * tool.length_m), _cylinder(tool.radius_m, tool.length_m)),
        "  </link>\n",
        '  <joint name="tip_joint" type="fixed">\n    <parent link="tool"/>\n    <child link="tip"/>\n'
        f'    <origin xyz="0 0 {_f(-tool.length_m)}" rpy="0 0 0"/>\n  </joint>\n',
        '  <link name="tip"/>\n',
        "</robot>\n",
    ]
    return "".join(parts)


def write_urdf(robot: Robot, path, payload_kg: float = 0.0) -> None:
    """Write :func:`urdf_text` of ``robot`` to ``path``."""
    text = urdf_text(robot, payload_kg)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


@dataclasses.dataclass
class _Body:
    """A moving body while reading: its links (the first joined by a movable joint, the rest by fixed ones),
    each link's pose at zero joint values, and the movable joints below it."""

    links: list
    poses: list
    children: list


def _fail(path, message: str):
    raise RobotError(f"{path}: {message}")


def _vec(v) -> str:
    return "(" + ", ".join(f"{0.0 if abs(c) < GEOMETRY_TOL else c:.6g}" for c in v) + ")"


def _origin(m) -> np.ndarray:
    return np.eye(4) if m is None else np.asarray(m, dtype=float)


def _load(path):
    """The yourdfpy robot and the ``<scara>`` element (or None) of the file at ``path``."""
    if not os.path.isfile(path):
        _fail(path, "no such file")
    try:
        root = ElementTree.parse(path).getroot()
    except (ElementTree.ParseError, OSError, UnicodeDecodeError) as exc:
        _fail(path, f"not well-formed XML ({exc})")
    if root.tag != "robot":
        _fail(path, f"the root element is <{root.tag}>, a URDF's is <robot>")
    import yourdfpy

    try:
        urdf = yourdfpy.URDF.load(path, build_scene_graph=False, load_meshes=False, load_collision_meshes=False)
    except Exception as exc:  # yourdfpy raises KeyError, ValueError, its own errors, lxml's: all mean a bad file
        detail = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        _fail(path, f"not a valid URDF ({type(exc).__name__}: {detail})")
    return urdf.robot, root.find("scara")


def _bodies(path, robot):
    """The chain of moving bodies from the root, and the four movable joints in order."""
    links = {link.name: link for link in robot.links}
    child_of = {}
    for joint in robot.joints:
        for role, name in (("parent", joint.parent), ("child", joint.child)):
            if name not in links:
                _fail(path, f"joint '{joint.name}' names {role} link '{name}', which is not defined")
        if joint.child in child_of:
            _fail(path, f"link '{joint.child}' is the child of two joints, '{child_of[joint.child].name}' and "
                        f"'{joint.name}'")
        if joint.type not in ("revolute", "continuous", "prismatic", "fixed"):
            _fail(path, f"joint '{joint.name}' is {joint.type}; an RRPR SCARA has only revolute, prismatic and "
                        f"fixed joints")
        child_of[joint.child] = joint
    roots = [name for name in links if name not in child_of]
    if len(roots) != 1:
        _fail(path, f"{len(roots)} root links ({', '.join(roots) or 'none: the joints form a loop'}), one expected")
    below = {}
    for joint in robot.joints:
        below.setdefault(joint.parent, []).append(joint)

    bodies, chain = [], []
    body = _Body([links[roots[0]]], [np.eye(4)], [])
    todo = [(roots[0], np.eye(4), body)]
    bodies.append(body)
    while todo:
        name, pose, owner = todo.pop()
        for joint in below.get(name, []):
            child_pose = pose @ _origin(joint.origin)
            if joint.type == "fixed":
                owner.links.append(links[joint.child])
                owner.poses.append(child_pose)
                todo.append((joint.child, child_pose, owner))
            else:
                new = _Body([links[joint.child]], [child_pose], [])
                owner.children.append((joint, child_pose, new))
                bodies.append(new)
                todo.append((joint.child, child_pose, new))
    reached = {link.name for b in bodies for link in b.links}
    if len(reached) != len(links):
        loose = ", ".join(sorted(set(links) - reached))
        _fail(path, f"links {loose} are not connected to the root link '{roots[0]}' (the joints form a loop)")
    for b in bodies:
        if len(b.children) > 1:
            names = ", ".join(f"'{j.name}'" for j, _, _ in b.children)
            _fail(path, f"not a chain: link '{b.links[0].name}' carries {len(b.children)} movable joints ({names})")
    movable = len(bodies) - 1
    if movable != 4:
        _fail(path, f"4 movable joints expected (an RRPR SCARA), found {movable}")
    b = bodies[0]
    out = [b]
    while b.children:
        joint, pose, b = b.children[0]
        chain.append((joint, pose))
        out.append(b)
    return out, chain


def _mass(body: _Body):
    """A body's mass [kg], centre (zero-configuration base frame) [m], ``izz`` about the vertical through
    the centre [kg m^2], and the first link's own inertial origin (for a massless body), merging its links."""
    items = []
    for link, pose in zip(body.links, body.poses):
        if link.inertial is None or link.inertial.mass is None:
            continue
        frame = pose @ _origin(link.inertial.origin)
        inertia = np.zeros((3, 3)) if link.inertial.inertia is None else np.asarray(link.inertial.inertia, float)
        izz = (frame[:3, :3] @ inertia @ frame[:3, :3].T)[2, 2]
        items.append((float(link.inertial.mass), frame[:3, 3], izz))
    if not items:
        return 0.0, None, 0.0
    total = sum(m for m, _, _ in items)
    centre = items[0][1] if total == 0.0 else sum(m * c for m, c, _ in items) / total
    izz = sum(i + m * float(np.sum((c[:2] - centre[:2]) ** 2)) for m, c, i in items)
    return total, centre, izz


def _shapes(body: _Body):
    """A body's vertical cylinders ``(radius, z_low, z_high, xy)`` and boxes ``(half_sizes_xy, z_low, z_high)``
    from its collision geometry, in the zero-configuration base frame."""
    cylinders, boxes = [], []
    for link, pose in zip(body.links, body.poses):
        for collision in link.collisions:
            frame = pose @ _origin(collision.origin)
            geometry = collision.geometry
            if geometry is None:
                continue
            centre, rot = frame[:3, 3], frame[:3, :3]
            if geometry.cylinder is not None:
                if np.hypot(rot[0, 2], rot[1, 2]) <= GEOMETRY_TOL:
                    half = 0.5 * geometry.cylinder.length
                    cylinders.append((geometry.cylinder.radius, centre[2] - half, centre[2] + half, centre[:2]))
            elif geometry.box is not None:
                size = np.asarray(geometry.box.size, dtype=float)
                half_z = 0.5 * float(np.abs(rot[2]) @ size)
                boxes.append((0.5 * size[:2], centre[2] - half_z, centre[2] + half_z))
    return cylinders, boxes


def _check_axis(path, k: int, joint, pose) -> float:
    """Joint ``k``'s type and world axis; returns the axis's z sign."""
    kind = "revolute" if joint.type == "continuous" else joint.type
    if kind != _KINDS[k]:
        _fail(path, f"joint {k + 1} '{joint.name}' is {joint.type}, an RRPR SCARA needs a {_KINDS[k]} "
                    f"{_ORDINALS[k]} joint")
    axis = np.array([1.0, 0.0, 0.0]) if joint.axis is None else np.asarray(joint.axis, dtype=float)
    norm = float(np.linalg.norm(axis))
    if norm == 0.0:
        _fail(path, f"joint {k + 1} '{joint.name}' has a zero axis")
    world = pose[:3, :3] @ (axis / norm)
    if math.hypot(world[0], world[1]) > GEOMETRY_TOL:
        _fail(path, f"joint {k + 1} '{joint.name}' axis is {_vec(world)} in the base frame, not vertical")
    sign = 1.0 if world[2] > 0 else -1.0
    if kind == "revolute" and sign < 0:
        _fail(path, f"joint {k + 1} '{joint.name}' turns about -z; q{k + 1} counts counter-clockwise seen from "
                    f"above (axis +z)")
    return sign


def _limits(path, k: int, joint, estimates: list):
    """Joint ``k``'s (lower, upper) [rad or m], velocity and effort limits, defaults named in ``estimates``."""
    limit = joint.limit
    lower = None if limit is None else limit.lower
    upper = None if limit is None else limit.upper
    if joint.type == "continuous" or lower is None or upper is None:
        if _KINDS[k] == "prismatic":
            _fail(path, f"joint 3 '{joint.name}' has no lower and upper limits; they give the stroke")
        lower, upper = PAPER_ROBOT.limits[k]
        estimates.add("limits")
    if not lower < upper:
        _fail(path, f"joint {k + 1} '{joint.name}' has lower limit {lower} >= upper limit {upper}")
    speed = None if limit is None else limit.velocity
    if speed is None or not speed > 0:
        speed = PAPER_ROBOT.speed_max[k]
        estimates.add("speed_max")
    effort = None if limit is None else limit.effort
    if effort is None or not effort > 0:
        effort = PAPER_ROBOT.torque_max[k]
        estimates.add("torque_max")
    return (float(lower), float(upper)), float(speed), float(effort)


def _link_body(path, k: int, body: _Body, start, end, default: LinkBody, estimates: set, field: str,
               extra_izz: float = 0.0) -> LinkBody:
    """Link ``k`` (1, 2) from its body, the world positions of its joint axis and of the next one."""
    length = float(end[0] - start[0])
    mass, centre, izz = _mass(body)
    if centre is None:
        com = 0.5 * length
        estimates.add(f"{field}.com_m")
    else:
        along = centre[:2] - start[:2]
        if abs(along[1]) > GEOMETRY_TOL:
            _fail(path, f"link {k} '{body.links[0].name}' has its centre of mass {along[1]:.6g} m off the line "
                        f"between its joints")
        com = float(along[0])
    cylinders, boxes = _shapes(body)
    if cylinders:
        radius = max(c[0] for c in cylinders)
    elif boxes:
        radius = float(min(min(b[0]) for b in boxes))
    else:
        radius = default.radius_m
        estimates.add(f"{field}.radius_m")
    spans = [(c[1], c[2]) for c in cylinders] + [(b[1], b[2]) for b in boxes]
    if spans:
        z_bottom, z_top = min(s[0] for s in spans), max(s[1] for s in spans)
    else:
        z_bottom = float(start[2])
        z_top = z_bottom + (default.z_top_m - default.z_bottom_m)
        estimates.update((f"{field}.z_bottom_m", f"{field}.z_top_m"))
    return LinkBody(length_m=length, radius_m=float(radius), z_bottom_m=float(z_bottom), z_top_m=float(z_top),
                    mass_kg=mass, com_m=com, inertia_kgm2=float(izz + extra_izz))


def _on_axis(path, what: str, body: _Body, axis_xy):
    """A body's mass, centre and izz, with a one-line error unless its centre is on the hand axis."""
    mass, centre, izz = _mass(body)
    if centre is not None and mass > 0 and float(np.hypot(*(centre[:2] - axis_xy))) > GEOMETRY_TOL:
        _fail(path, f"the {what} '{body.links[0].name}' has its centre of mass off the J3/J4 axis")
    return mass, izz


def _tuples(value):
    """JSON's lists as tuples, nested ones too (the :class:`Robot` fields are tuples)."""
    return tuple(_tuples(v) for v in value) if isinstance(value, list) else value


def _extras_from(path, element, estimates: set) -> dict:
    """The ``<scara>`` element's fields; without one, a description, a source and :data:`_DEFAULTED` from
    :data:`PAPER_ROBOT`, named in ``estimates``."""
    if element is None:
        estimates.update(_DEFAULTED)
        out = {k: getattr(PAPER_ROBOT, k) for k in _DEFAULTED}
        out.update(description=f"read from the URDF {os.path.basename(path)}", source=f"the URDF {path}")
        return out
    known = {f.name for f in dataclasses.fields(Robot)} - _URDF_FIELDS
    out = {}
    for key, text in element.attrib.items():
        if key not in known:
            _fail(path, f"<scara> element: unknown field '{key}'")
        try:
            out[key] = _tuples(json.loads(text))
        except ValueError as exc:
            _fail(path, f"<scara> element: field '{key}' is not JSON ({exc})")
    return out


def robot_from_urdf(path) -> Robot:
    """The :class:`scara.model.robot.Robot` of the URDF file at ``path`` (module docstring), parsed with yourdfpy.

    A file that is missing, not XML, not a URDF, or not an RRPR chain as the
    module docstring states raises :class:`scara.model.robot.RobotError` with
    one line naming the file and what differs.
    """
    path = os.fspath(path)
    urdf, element = _load(path)
    bodies, chain = _bodies(path, urdf)
    estimates: set = set()
    signs, limits, speeds, efforts = [], [], [], []
    for k, (joint, pose) in enumerate(chain):
        signs.append(_check_axis(path, k, joint, pose))
        lim, speed, effort = _limits(path, k, joint, estimates)
        limits.append(lim)
        speeds.append(speed)
        efforts.append(effort)
    p1, p2, p3, p4 = (pose[:3, 3] for _, pose in chain)
    for k, (a, b) in enumerate(((p1, p2), (p2, p3)), start=1):
        d = b[:2] - a[:2]
        if abs(d[1]) > GEOMETRY_TOL or d[0] <= GEOMETRY_TOL:
            _fail(path, f"at zero joint values link {k} points {math.degrees(math.atan2(d[1], d[0])):.6g} deg "
                        f"from the base's +x axis (length {math.hypot(*d):.6g} m); q{k} = 0 must put it along +x")
    if float(np.hypot(*(p4[:2] - p3[:2]))) > GEOMETRY_TOL:
        _fail(path, f"joint 4 '{chain[3][0].name}' is {np.hypot(*(p4[:2] - p3[:2])):.6g} m off joint 3's axis")
    (lo3, hi3) = limits[2]
    flange_z = float(p4[2] + (hi3 if signs[2] > 0 else -lo3))
    limits[2] = (0.0, hi3 - lo3)

    base, body1, body2, shaft, roll = bodies
    column = _shapes(base)[0]
    if column:
        column_radius, column_top = float(column[0][0]), float(column[0][2])
    else:
        column_radius, column_top = PAPER_ROBOT.column_radius_m, PAPER_ROBOT.column_top_m
        estimates.update(("column_radius_m", "column_top_m"))

    shaft_mass, shaft_izz = _on_axis(path, "shaft", shaft, p3[:2])
    tool_mass, roll_izz = _on_axis(path, "tool", roll, p3[:2])
    shaft_cyl, tool_cyl = _shapes(shaft)[0], _shapes(roll)[0]
    if shaft_cyl:
        shaft_radius, shaft_length = float(shaft_cyl[0][0]), float(shaft_cyl[0][2] - shaft_cyl[0][1])
    else:
        shaft_radius, shaft_length = PAPER_ROBOT.shaft_radius_m, PAPER_ROBOT.shaft_length_m
        estimates.update(("shaft_radius_m", "shaft_length_m"))
    if tool_cyl:
        tool_radius, tool_length = float(tool_cyl[0][0]), float(tool_cyl[0][2] - tool_cyl[0][1])
    else:
        tool_radius, tool_length = PAPER_ROBOT.tool.radius_m, PAPER_ROBOT.tool.length_m
        estimates.add("tool")
    roll_inertia = roll_izz - 0.5 * tool_mass * tool_radius**2
    if roll_inertia < 0.0:
        if roll_inertia < -1e-12 * max(1.0, roll_izz):
            _fail(path, f"the tool '{roll.links[0].name}' turns {roll_izz:.6g} kg m^2 about its axis, less than a "
                        f"solid cylinder of its mass and collision radius ({0.5 * tool_mass * tool_radius**2:.6g})")
        roll_inertia = 0.0

    link1 = _link_body(path, 1, body1, p1, p2, PAPER_ROBOT.link1, estimates, "link1")
    link2 = _link_body(path, 2, body2, p2, p3, PAPER_ROBOT.link2, estimates, "link2", extra_izz=shaft_izz)
    extras = _extras_from(path, element, estimates)
    named, notes = tuple(extras.pop("estimates", ())), tuple(extras.pop("estimate_notes", ()))
    added = tuple(sorted(estimates - set(named)))
    if added:
        named, notes = named + added, (notes + (DEFAULT_NOTE,) * len(added) if len(notes) == len(named) else notes)
    try:
        return Robot(
            name=urdf.name, link1=link1, link2=link2, column_radius_m=column_radius, column_top_m=column_top,
            stroke_m=limits[2][1], flange_z_m=flange_z, shaft_radius_m=shaft_radius, shaft_length_m=shaft_length,
            shaft_mass_kg=shaft_mass, roll_inertia_kgm2=float(roll_inertia),
            tool=Tool(radius_m=tool_radius, length_m=tool_length, mass_kg=tool_mass),
            limits=tuple(limits), speed_max=tuple(speeds), torque_max=tuple(efforts),
            estimates=named, estimate_notes=notes, **extras,
        )
    except TypeError as exc:
        _fail(path, f"<scara> element: {exc}")
