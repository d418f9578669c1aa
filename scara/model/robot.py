"""The four-axis SCARA (RRPR): its bodies, heights, masses, limits and published figures, read from robot files.

A real SCARA has, beyond the paper's two revolute joints J1 and J2, a vertical
prismatic axis J3 (the ball-screw spline shaft at the end of link 2) and a tool
roll J4 about that shaft. Its joint values are ``(q1, q2, d3, q4)``: ``q1`` and
``q2`` [rad] as in :mod:`scara.model.arm`; ``d3`` [m] how far the shaft has
moved **down from the top** of its stroke (``0 <= d3 <= stroke_m``, the sign
convention of real SCARAs, whose J3 reads 0 at the top); ``q4`` [rad] the tool
roll relative to link 2.

Heights ``z`` [m] are measured up from the robot's mounting face (the cell's
``z = 0``). The bodies, each a vertical extrusion of a plane shape:

* the **base column**: a vertical cylinder of ``column_radius_m`` on the base
  axis, ``0 <= z <= column_top_m``;
* **link i** (1, 2): the capsule of radius ``radius_m`` around the segment from
  its joint to the next, swept over its slab ``z_bottom_m <= z <= z_top_m``;
* the **shaft**: a vertical cylinder of ``shaft_radius_m`` on the hand axis
  from the flange (its lower end, at ``flange_z_m - d3``) up ``shaft_length_m``;
* the **tool**: a vertical cylinder of ``tool.radius_m``, ``tool.length_m`` long,
  hanging from the flange: its tip is at ``z_tip = flange_z_m - d3 - tool.length_m``
  (:meth:`Robot.tip_z_m`).

Robot files are read by :mod:`scara.model.robot_files` (its docstring gives the format).
"""

from __future__ import annotations

import dataclasses
import math

from .arm import Arm

class RobotError(ValueError):
    """A robot file or URDF is missing, malformed, or describes an impossible robot."""


@dataclasses.dataclass(frozen=True)
class LinkBody:
    """One horizontal link: its length, its capsule radius, its slab, and its mass properties.

    ``com_m``: the centre of mass's distance from the link's own joint along
    the link [m]; ``inertia_kgm2``: the moment of inertia about the vertical
    axis through the centre of mass [kg m^2].
    """

    length_m: float
    radius_m: float
    z_bottom_m: float
    z_top_m: float
    mass_kg: float
    com_m: float
    inertia_kgm2: float


@dataclasses.dataclass(frozen=True)
class Tool:
    """The tool on the flange: a vertical cylinder (radius, length [m]) and its mass [kg]."""

    radius_m: float
    length_m: float
    mass_kg: float


@dataclasses.dataclass(frozen=True)
class Robot:
    """A four-axis SCARA (module docstring). Joint ranges in radians and metres, speeds in rad/s and m/s.

    ``limits`` is ``((q1_lo, q1_hi), (q2_lo, q2_hi), (0, stroke_m), (q4_lo, q4_hi))``;
    ``speed_max``, ``accel_max`` and ``torque_max`` are per joint in the same
    order (rad/s, m/s; rad/s^2, m/s^2; N m, N: the largest force or torque each
    motor gives, where a simulated controller saturates). ``shaft_mass_kg`` is the mass J3 moves (the shaft
    and the flange), ``roll_inertia_kgm2`` the inertia J4 turns about the
    shaft (without the tool and the payload). ``cycle_time_s`` is the maker's
    published standard cycle (None where there is none), with the payload it
    is published for, and its conditions as published; ``repeatability_m``
    the published J1 + J2 repeatability (+-) and ``robot_mass_kg`` the
    published mass of the whole robot (None where not published).
    ``estimates`` names the fields (as a robot file names them: a key, a
    table's key, a table) that are our estimates rather than the maker's
    figures, and ``estimate_notes`` says, for each, how it was estimated;
    ``source`` cites the datasheet.
    """

    name: str
    description: str
    source: str
    link1: LinkBody
    link2: LinkBody
    column_radius_m: float
    column_top_m: float
    stroke_m: float
    flange_z_m: float
    shaft_radius_m: float
    shaft_length_m: float
    shaft_mass_kg: float
    roll_inertia_kgm2: float
    tool: Tool
    payload_rated_kg: float
    payload_max_kg: float
    limits: tuple[tuple[float, float], ...]
    speed_max: tuple[float, ...]
    accel_max: tuple[float, ...]
    torque_max: tuple[float, ...]
    cycle_time_s: float | None = None
    cycle_payload_kg: float | None = None
    estimates: tuple[str, ...] = ()
    estimate_notes: tuple[str, ...] = ()
    cycle_conditions: str = ""
    repeatability_m: float | None = None
    robot_mass_kg: float | None = None

    @property
    def arm(self) -> Arm:
        """The planar two-link arm of J1 and J2 (:class:`scara.model.arm.Arm`): the link lengths, with link 1's
        mass lumped at the elbow and everything link 2 carries (link 2, the shaft, the tool) at the hand, as the
        paper's point-mass model has them (eqs. (4)-(5))."""
        hand = self.link2.mass_kg + self.shaft_mass_kg + self.tool.mass_kg
        return Arm(l1_m=self.link1.length_m, l2_m=self.link2.length_m, m1_kg=self.link1.mass_kg, m2_kg=hand)

    def tip_z_m(self, d3_m):
        """The tool tip's height [m] at J3 value ``d3_m`` (down from the top): ``flange_z_m - d3 - tool.length_m``."""
        return self.flange_z_m - d3_m - self.tool.length_m

    def d3_for_tip_m(self, tip_z_m):
        """The J3 value [m] that puts the tool tip at height ``tip_z_m`` (the inverse of :meth:`tip_z_m`)."""
        return self.flange_z_m - self.tool.length_m - tip_z_m

    @property
    def tip_range_m(self) -> tuple[float, float]:
        """The lowest and highest tool-tip heights [m] over the stroke."""
        return self.tip_z_m(self.stroke_m), self.tip_z_m(0.0)


#: The figures of :data:`PAPER_ROBOT` that the paper does not give, and how each was chosen.
_PAPER_ESTIMATES = (
    ("link1.radius_m", "a capsule of 80 mm across, our choice"),
    ("link1.z_bottom_m", "link 1's slab set on the column, 60 mm thick"),
    ("link1.z_top_m", "link 1's slab set on the column, 60 mm thick"),
    ("link2.radius_m", "a capsule of 70 mm across, a little narrower than link 1"),
    ("link2.z_bottom_m", "link 2's slab set right under link 1's, 60 mm thick"),
    ("link2.z_top_m", "link 2's slab set right under link 1's, 60 mm thick"),
    ("column_radius_m", "a column of 160 mm across, wider than link 1"),
    ("column_top_m", "the column up to link 1's slab"),
    ("stroke_m", "200 mm, our choice"),
    ("flange_z_m", "the flange 20 mm under link 2 at the top of the stroke"),
    ("shaft_radius_m", "a 20 mm ball-screw spline"),
    ("shaft_length_m", "the shaft from the flange up through link 2 with room above it"),
    ("shaft_mass_kg", "part of the paper's 4.277 kg at the hand, the rest (1 kg) split between the shaft and "
                      "the tool"),
    ("roll_inertia_kgm2", "a 0.8 kg shaft of 10 mm radius turning about its axis (m r^2 / 2 = 4e-5), "
                          "rounded up for the pulley"),
    ("tool", "a 40 mm wide, 100 mm long gripper of 0.2 kg: the rest of the paper's mass at the hand"),
    ("payload_rated_kg", "1 kg, our choice"),
    ("payload_max_kg", "3 kg, our choice"),
    ("limits", "J1 and J2 a full turn (the paper's arm has no limits), J4 two turns"),
    ("speed_max", "3 rad/s for J1 and J2, 1 m/s for J3, 6 rad/s for J4: round figures"),
    ("accel_max", "20 rad/s^2 for J1 and J2, 10 m/s^2 for J3, 40 rad/s^2 for J4: round figures"),
    ("torque_max", "60 and 20 N m for J1 and J2 (the time-optimal timing's default torque limits), 120 N for J3 "
                   "(1.5 times what accel_max and gravity take with the largest payload), 1 N m for J4"),
)

#: The paper's arm (section 2.3) made a four-axis SCARA: J1 and J2 as the paper gives them (link lengths, and the
#: masses of eqs. (4)-(5): 7.872 kg at the elbow; 4.277 kg at the hand, of which link 2 is 3.277 kg and the shaft and
#: the tool the rest), everything else our choice, stated in ``estimates``. :attr:`Robot.arm` is the paper's arm.
PAPER_ROBOT = Robot(
    name="paper",
    description="the paper's two-link arm with a vertical axis, a tool roll and a tool (heights, stroke, J3 and J4 "
                "our choice)",
    source="J1 and J2: the paper (section 2.3); the rest: estimates of this project",
    link1=LinkBody(length_m=0.35, radius_m=0.04, z_bottom_m=0.40, z_top_m=0.46, mass_kg=7.872, com_m=0.35,
                   inertia_kgm2=0.0),
    link2=LinkBody(length_m=0.30, radius_m=0.035, z_bottom_m=0.34, z_top_m=0.40, mass_kg=3.277, com_m=0.30,
                   inertia_kgm2=0.0),
    column_radius_m=0.08, column_top_m=0.40,
    stroke_m=0.20, flange_z_m=0.32, shaft_radius_m=0.01, shaft_length_m=0.35, shaft_mass_kg=0.8,
    roll_inertia_kgm2=1e-4,
    tool=Tool(radius_m=0.02, length_m=0.10, mass_kg=0.2),
    payload_rated_kg=1.0, payload_max_kg=3.0,
    limits=((-math.pi, math.pi), (-math.pi, math.pi), (0.0, 0.20), (-2 * math.pi, 2 * math.pi)),
    speed_max=(3.0, 3.0, 1.0, 6.0),
    accel_max=(20.0, 20.0, 10.0, 40.0),
    torque_max=(60.0, 20.0, 120.0, 1.0),
    estimates=tuple(field for field, _ in _PAPER_ESTIMATES),
    estimate_notes=tuple(note for _, note in _PAPER_ESTIMATES),
)
