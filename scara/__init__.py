"""Reference replication of "Trajectory Planning of a SCARA Manipulator using
PRM for Collision Avoidance": arm model, obstacle maps and scenarios.

Public names (arrays have shape (..., 2); radians, metres in the map frame,
newton metres):

* :data:`PAPER_ARM`, :class:`Arm`: the arm's parameters (paper section 2).
* :func:`forward_kinematics`, :func:`inverse_kinematics` (eqs. (1)-(2),
  corrected), :class:`UnreachableError`.
* :func:`inverse_dynamics`, :func:`forward_dynamics`, :func:`mass_matrix`
  (eqs. (3)-(5)) and :func:`paper_printed_torques` (eqs. (6)-(7) as printed).
* :func:`load_scenario`, :class:`Scenario`, :class:`ScenarioError`.
* :func:`plan` (build a PRM roadmap and query it, paper section 3) and its
  steps: :func:`make_problem` (a scenario seen through a state space),
  :class:`PRM`, :class:`PRMStar`, :class:`LazyPRM`, :class:`LazyPRMStar`
  (:func:`make_planner`, :data:`PLANNERS`), :class:`PlanResult`,
  :func:`load_planner`; and :func:`shortest_path`, the exact shortest
  collision-free path that PRM results are measured against.
* The whole arm (beyond the paper): ``plan(..., space="joint")``,
  :class:`JointSpace`, :class:`BaseInObstacleError`, :class:`EndError`; the
  joint-space grid reference is ``make_problem(scenario, "joint").optimum``.
* :mod:`scara.motion`: from a path to a timed motion (loaded on first use).
"""

from .model.arm import PAPER_ARM, Arm, UnreachableError, forward_kinematics, inverse_kinematics, is_reachable
from .model.dynamics import (
    coriolis_matrix,
    forward_dynamics,
    gravity_torque,
    inverse_dynamics,
    mass_matrix,
    model_coefficients,
    paper_printed_torques,
)
from .geometry.obstacles import Circle, Polygon, Rectangle
from .planning.prm import (
    PLANNERS,
    PRM,
    LazyPRM,
    LazyPRMStar,
    PlanResult,
    PRMSettings,
    PRMStar,
    Roadmap,
    SettingsError,
    load_planner,
    make_planner,
    plan,
)
from .planning.problem import EndError, Problem, make_problem
from .planning.hand.reference import ReferencePath, shortest_path
from .world.scenario import Scenario, ScenarioError, bundled_scenarios, load_scenario
from .planning.samplers import NoFreeSpaceError
from .planning.hand.space import CartesianSpace
from .planning.joint.space import JointSpace
from .planning.joint.validity import BaseInObstacleError

__all__ = [
    "motion",
    "PAPER_ARM",
    "Arm",
    "UnreachableError",
    "forward_kinematics",
    "inverse_kinematics",
    "is_reachable",
    "mass_matrix",
    "coriolis_matrix",
    "gravity_torque",
    "inverse_dynamics",
    "forward_dynamics",
    "model_coefficients",
    "paper_printed_torques",
    "Circle",
    "Rectangle",
    "Polygon",
    "Scenario",
    "ScenarioError",
    "load_scenario",
    "bundled_scenarios",
    "CartesianSpace",
    "JointSpace",
    "BaseInObstacleError",
    "EndError",
    "PRMSettings",
    "Problem",
    "make_problem",
    "PRM",
    "PRMStar",
    "LazyPRM",
    "LazyPRMStar",
    "PLANNERS",
    "make_planner",
    "load_planner",
    "Roadmap",
    "PlanResult",
    "plan",
    "ReferencePath",
    "shortest_path",
    "SettingsError",
    "NoFreeSpaceError",
]


def __getattr__(name: str):
    # scara.motion (the motion API) loads on first use: `import scara` stays light.
    if name == "motion":
        import importlib

        return importlib.import_module(".motion", __name__)
    raise AttributeError(f"module 'scara' has no attribute {name!r}")
