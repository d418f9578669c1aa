"""Robot files: a four-axis SCARA (:class:`scara.model.robot.Robot`) read from TOML, or from a URDF.

A robot file (``data/robots/NAME.toml``, read by :func:`load_robot`) is TOML
in metres, kilograms, seconds and degrees, the unit in every key's name;
angles are degrees in the file and radians in :class:`Robot`. Its keys are
the fields of :class:`Robot`::

    name = "paper"                    # the robot's name (a bundled file's is its file name)
    description = "..."
    source = "maker, model, document, year, URL"
    column_radius_m = 0.08            # the base column: radius, and top height above the mounting face
    column_top_m = 0.40
    stroke_m = 0.20                   # J3's stroke: d3 in [0, stroke_m]
    flange_z_m = 0.32                 # the shaft's lower end (the flange) at the top of the stroke
    shaft_radius_m = 0.01
    shaft_length_m = 0.35             # from the flange up
    shaft_mass_kg = 0.8               # what J3 moves (shaft and flange)
    roll_inertia_kgm2 = 1e-4          # what J4 turns, without the tool and the payload
    payload_rated_kg = 1.0            # the rated and the largest payload
    payload_max_kg = 3.0
    cycle_time_s = 0.44               # optional: the maker's standard cycle (25 mm up, 300 mm across,
    cycle_payload_kg = 2.0            #   25 mm down, and back), the payload it is published for,
    cycle_conditions = "..."          #   and its conditions as published
    repeatability_m = 2e-5            # optional: the published J1 + J2 repeatability (+-) [m]
    robot_mass_kg = 17.0              # optional: the published mass of the whole robot, cables left out

    [link1]                           # and [link2]: each link's body and mass properties
    length_m = 0.35                   # joint to next joint
    radius_m = 0.04                   # the capsule's radius
    z_bottom_m = 0.40                 # the slab it sweeps, above the mounting face
    z_top_m = 0.46
    mass_kg = 7.872
    com_m = 0.35                      # the centre of mass, from the link's joint along it, in [0, length_m]
    inertia_kgm2 = 0.0                # about the vertical axis through the centre of mass

    [tool]
    radius_m = 0.02
    length_m = 0.10                   # it hangs from the flange: the tip is at flange_z_m - d3 - length_m
    mass_kg = 0.2

    [limits]                          # J3's range is [0, stroke_m]
    q1_deg = [-180, 180]
    q2_deg = [-180, 180]
    q4_deg = [-360, 360]

    [speed_max]                       # the largest joint speeds
    q1_dps = 171.88733853924697       # [deg/s]
    q2_dps = 171.88733853924697
    d3_mps = 1.0                      # [m/s]
    q4_dps = 343.77467707849394

    [accel_max]                       # the largest joint accelerations
    q1_dps2 = 1145.9155902616465      # [deg/s^2]
    q2_dps2 = 1145.9155902616465
    d3_mps2 = 10.0                    # [m/s^2]
    q4_dps2 = 2291.831180523293

    [torque_max]                      # the largest motor torques (forces for J3)
    q1_nm = 60.0                      # [N m]
    q2_nm = 20.0
    d3_n = 120.0                      # [N]
    q4_nm = 1.0

    [estimates]                       # the figures that are not the maker's, each with how it was estimated
    "link1.radius_m" = "..."          # a key ("stroke_m"), a table's key ("link1.mass_kg") or a table ("tool")

Every field is required but the optional ones marked above. The checks, each
error naming the file and the field (:class:`RobotError`): every number
finite; lengths, radii, masses, speeds, accelerations, torques and payloads positive
(the inertias and ``com_m`` at least 0); each slab ``z_bottom_m < z_top_m``
above the mounting face; the column not above link 1's slab; the flange
below link 2's slab; each limit ``lo < hi`` (J1 and J2 within +-360 deg, J4
within +-720 deg); ``payload_rated_kg <= payload_max_kg``; the cycle's
payload at most the largest; and the tool tip's range over the stroke within
``[0, flange_z_m]`` (a longer tool would put the tip below the mounting face
at the bottom of the stroke). A ``.urdf`` path is read by
:func:`scara.model.urdf.robot_from_urdf`.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

from .. import _toml
from ..paths import ROBOTS
from .robot import LinkBody, Robot, RobotError, Tool


def bundled_robots() -> list[str]:
    """Names of the robots shipped in ``data/robots``."""
    return _toml.bundled(ROBOTS)


def load_robot(name_or_path: str | os.PathLike) -> Robot:
    """Load a bundled robot by name (``"paper"``, :func:`bundled_robots`), a robot file by path (the module
    docstring), or a URDF by its path ending in ``.urdf`` (:func:`scara.model.urdf.robot_from_urdf`).

    Raises :class:`RobotError` on bad input, naming the file and the field (a missing, unreadable, empty or
    non-UTF-8 file, malformed TOML, a missing, unknown or impossible field), and ``TypeError`` naming the
    argument if ``name_or_path`` is not a string or a path.
    """
    path = _toml.resolve(name_or_path, ROBOTS, "robot", RobotError, suffixes=(".toml", ".urdf"))
    if path.suffix.lower() == ".urdf":
        from .urdf import robot_from_urdf  # URDF files are parsed only when one is given

        return robot_from_urdf(path)
    doc = _toml.read(path, RobotError, "a robot needs name, description, source, its bodies, limits and speeds")
    return _parse(doc, path)


def as_robot(value, name: str = "robot") -> Robot:
    """``value`` as a :class:`Robot`: itself, or the robot that :func:`load_robot` loads for a name or a path.

    Raises ``TypeError`` naming ``name`` for anything else, and :class:`RobotError` (a ``ValueError``) for a
    name or file that is not a robot.
    """
    if isinstance(value, Robot):
        return value
    if isinstance(value, (str, os.PathLike)):
        return load_robot(value)
    raise TypeError(f"{name} must be a scara.model.robot.Robot, a bundled robot name ({', '.join(bundled_robots())}) "
                    f"or a path to a robot file, got {type(value).__name__} {value!r}")


# ---- parsing --------------------------------------------------------------------------

#: The fields of a robot file, True where required (the module docstring).
_TOP_FIELDS = {"name": True, "description": True, "source": True,
               "column_radius_m": True, "column_top_m": True, "stroke_m": True, "flange_z_m": True,
               "shaft_radius_m": True, "shaft_length_m": True, "shaft_mass_kg": True, "roll_inertia_kgm2": True,
               "payload_rated_kg": True, "payload_max_kg": True,
               "cycle_time_s": False, "cycle_payload_kg": False, "cycle_conditions": False,
               "repeatability_m": False, "robot_mass_kg": False,
               "link1": True, "link2": True, "tool": True, "limits": True, "speed_max": True, "accel_max": True,
               "torque_max": True, "estimates": False}
_LINK_FIELDS = {name: True for name in ("length_m", "radius_m", "z_bottom_m", "z_top_m", "mass_kg", "com_m",
                                        "inertia_kgm2")}
_TOOL_FIELDS = {"radius_m": True, "length_m": True, "mass_kg": True}
#: J1, J2 and J4's limits [deg] and how far each may reach either way.
_LIMIT_FIELDS = {"q1_deg": True, "q2_deg": True, "q4_deg": True}
_LIMIT_SPAN_DEG = {"q1_deg": 360.0, "q2_deg": 360.0, "q4_deg": 720.0}
_SPEED_FIELDS = {"q1_dps": True, "q2_dps": True, "d3_mps": True, "q4_dps": True}
_ACCEL_FIELDS = {"q1_dps2": True, "q2_dps2": True, "d3_mps2": True, "q4_dps2": True}
_TORQUE_FIELDS = {"q1_nm": True, "q2_nm": True, "d3_n": True, "q4_nm": True}
_TABLES = {"link1": _LINK_FIELDS, "link2": _LINK_FIELDS, "tool": _TOOL_FIELDS, "limits": _LIMIT_FIELDS,
           "speed_max": _SPEED_FIELDS, "accel_max": _ACCEL_FIELDS, "torque_max": _TORQUE_FIELDS}
#: What ``[estimates]`` may name: a field, a table's field or a whole table.
_ESTIMABLE = ({k for k, _ in _TOP_FIELDS.items() if k not in ("name", "description", "source", "estimates")}
              | {f"{table}.{k}" for table, spec in _TABLES.items() for k in spec})


def _parse(doc: dict, path: Path) -> Robot:
    ctx = _toml.Fields(path, RobotError, _TOP_FIELDS)
    ctx.misplaced([(name, doc.get(name), spec) for name, spec in _TABLES.items()])
    ctx.fields(doc, "", _TOP_FIELDS)
    for table, spec in _TABLES.items():
        ctx.fields(doc[table], table, spec)
    name = ctx.string(doc["name"], "name")
    if not name.strip():
        raise ctx.fail("name", "must not be empty")
    description = ctx.string(doc["description"], "description")
    source = ctx.string(doc["source"], "source")

    link1 = _parse_link(ctx, doc["link1"], "link1")
    link2 = _parse_link(ctx, doc["link2"], "link2")
    tool = Tool(**{k: (ctx.nonnegative if k == "mass_kg" else ctx.positive)(doc["tool"][k], f"tool.{k}")
                   for k in _TOOL_FIELDS})
    top = {k: ctx.positive(doc[k], k) for k in ("column_radius_m", "column_top_m", "stroke_m", "flange_z_m",
                                                "shaft_radius_m", "shaft_length_m", "shaft_mass_kg",
                                                "payload_rated_kg", "payload_max_kg")}
    top["roll_inertia_kgm2"] = ctx.nonnegative(doc["roll_inertia_kgm2"], "roll_inertia_kgm2")
    if top["column_top_m"] > link1.z_bottom_m:
        raise ctx.fail("column_top_m", f"{top['column_top_m']:g} m is above link1.z_bottom_m = "
                                       f"{link1.z_bottom_m:g} m (link 1 sits on the column)")
    if not top["flange_z_m"] < link2.z_bottom_m:
        raise ctx.fail("flange_z_m", f"{top['flange_z_m']:g} m must be below link2.z_bottom_m = "
                                     f"{link2.z_bottom_m:g} m (the flange hangs below link 2)")
    tip_low = top["flange_z_m"] - top["stroke_m"] - tool.length_m
    if tip_low < 0:
        raise ctx.fail("tool.length_m", f"{tool.length_m:g} m is too long: at the bottom of the stroke "
                                        f"({top['stroke_m']:g} m) the tip would be {-tip_low:.6g} m below the "
                                        f"mounting face (flange_z_m - stroke_m - tool.length_m must be at least 0)")
    if top["payload_rated_kg"] > top["payload_max_kg"]:
        raise ctx.fail("payload_rated_kg", f"{top['payload_rated_kg']:g} kg is above payload_max_kg = "
                                           f"{top['payload_max_kg']:g} kg")

    limits = []
    for key in ("q1_deg", "q2_deg", "q4_deg"):
        field = f"limits.{key}"
        lo, hi = ctx.pair(doc["limits"][key], field)
        if not lo < hi:
            raise ctx.fail(field, f"lower limit must be below upper limit, got [{lo:g}, {hi:g}]")
        span = _LIMIT_SPAN_DEG[key]
        if lo < -span or hi > span:
            raise ctx.fail(field, f"limits must lie in [{-span:g}, {span:g}] degrees, got [{lo:g}, {hi:g}]")
        limits.append((math.radians(lo), math.radians(hi)))
    limits.insert(2, (0.0, top["stroke_m"]))
    speed = tuple((math.radians if key.endswith("_dps") else float)(ctx.positive(doc["speed_max"][key],
                                                                                 f"speed_max.{key}"))
                  for key in _SPEED_FIELDS)
    accel = tuple((math.radians if key.endswith("_dps2") else float)(ctx.positive(doc["accel_max"][key],
                                                                                  f"accel_max.{key}"))
                  for key in _ACCEL_FIELDS)
    torque = tuple(ctx.positive(doc["torque_max"][key], f"torque_max.{key}") for key in _TORQUE_FIELDS)

    optional = {k: ctx.positive(doc[k], k) if k in doc else None
                for k in ("cycle_time_s", "cycle_payload_kg", "repeatability_m", "robot_mass_kg")}
    if optional["cycle_payload_kg"] is not None:
        if optional["cycle_time_s"] is None:
            raise ctx.fail("cycle_payload_kg", "given without cycle_time_s (the payload of which cycle?)")
        if optional["cycle_payload_kg"] > top["payload_max_kg"]:
            raise ctx.fail("cycle_payload_kg", f"{optional['cycle_payload_kg']:g} kg is above payload_max_kg = "
                                               f"{top['payload_max_kg']:g} kg")
    conditions = ctx.string(doc.get("cycle_conditions", ""), "cycle_conditions")
    if conditions and optional["cycle_time_s"] is None:
        raise ctx.fail("cycle_conditions", "given without cycle_time_s (the conditions of which cycle?)")
    estimates, notes = _parse_estimates(ctx, doc.get("estimates", {}))
    return Robot(name=name, description=description, source=source, link1=link1, link2=link2,
                 column_radius_m=top["column_radius_m"], column_top_m=top["column_top_m"],
                 stroke_m=top["stroke_m"], flange_z_m=top["flange_z_m"], shaft_radius_m=top["shaft_radius_m"],
                 shaft_length_m=top["shaft_length_m"], shaft_mass_kg=top["shaft_mass_kg"],
                 roll_inertia_kgm2=top["roll_inertia_kgm2"], tool=tool,
                 payload_rated_kg=top["payload_rated_kg"], payload_max_kg=top["payload_max_kg"],
                 limits=tuple(limits), speed_max=speed, accel_max=accel, torque_max=torque,
                 cycle_time_s=optional["cycle_time_s"], cycle_payload_kg=optional["cycle_payload_kg"],
                 estimates=estimates, estimate_notes=notes, cycle_conditions=conditions,
                 repeatability_m=optional["repeatability_m"], robot_mass_kg=optional["robot_mass_kg"])


def _parse_link(ctx: _toml.Fields, table: dict, where: str) -> LinkBody:
    """``[link1]`` or ``[link2]``: positive length, radius and mass; a slab ``0 <= z_bottom_m < z_top_m``; the
    centre of mass on the link (``0 <= com_m <= length_m``); an inertia at least 0."""
    values = {k: ctx.positive(table[k], f"{where}.{k}") for k in ("length_m", "radius_m", "mass_kg")}
    bottom = ctx.nonnegative(table["z_bottom_m"], f"{where}.z_bottom_m")
    top = ctx.number(table["z_top_m"], f"{where}.z_top_m")
    if not bottom < top:
        raise ctx.fail(f"{where}.z_top_m", f"the slab's top must be above its bottom, got z_bottom_m = "
                                           f"{bottom:g} m, z_top_m = {top:g} m")
    com = ctx.nonnegative(table["com_m"], f"{where}.com_m")
    if com > values["length_m"]:
        raise ctx.fail(f"{where}.com_m", f"{com:g} m is beyond the link's length {values['length_m']:g} m (the "
                                         f"centre of mass lies on the link)")
    inertia = ctx.nonnegative(table["inertia_kgm2"], f"{where}.inertia_kgm2")
    return LinkBody(length_m=values["length_m"], radius_m=values["radius_m"], z_bottom_m=bottom, z_top_m=top,
                    mass_kg=values["mass_kg"], com_m=com, inertia_kgm2=inertia)


def _parse_estimates(ctx: _toml.Fields, table) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """``[estimates]``: each key a field of the file (:data:`_ESTIMABLE`) or one of its tables, each value a
    non-empty sentence saying how it was estimated; in file order."""
    if not isinstance(table, dict):
        raise ctx.fail("estimates", f"must be a table of field = \"how it was estimated\", got "
                                    f"{type(table).__name__}")
    fields, notes = [], []
    for key, note in table.items():
        field = f"estimates.{key}"
        if key not in _ESTIMABLE and key not in _TABLES:
            raise ctx.fail(field, "names no field of a robot file (a key such as \"stroke_m\", a table's key "
                                  "such as \"link1.mass_kg\", or a table such as \"tool\")")
        if not isinstance(note, str):
            hint = ("; write a table's field in quotes, \"link1.mass_kg\" = \"...\"" if isinstance(note, dict) else
                    f"; if {key} is meant as a top-level field, write it before the first [table] header (in TOML "
                    f"a key after the [estimates] header belongs to that table)" if key in _TOP_FIELDS else "")
            raise ctx.fail(field, f"must be a string saying how the figure was estimated, got "
                                  f"{type(note).__name__} {note!r}{hint}")
        if not note.strip():
            raise ctx.fail(field, "must say how the figure was estimated, got an empty string")
        fields.append(key)
        notes.append(note)
    return tuple(fields), tuple(notes)
