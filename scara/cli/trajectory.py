"""``trajectory SCENARIO``: plan, then time the path and compute the joint motion, torques and figures.

``--timing quintic`` (the default) times each edge rest to rest with a
minimum-jerk quintic under the hand (or joint) limits; ``--timing optimal``
gives the shortest motion within joint speed, acceleration and torque limits
(TOPP-RA); ``--timing jerk`` the shortest ruckig profile within those and a
joint jerk limit (``--jerk-max``). The answer (text, or JSON with
:data:`~scara.cli.schema.TRAJECTORY_KEYS`) holds the plan's keys, the
motion's figures (:class:`scara.motion.report.MotionReport`) and, in JSON,
the sampled table's columns.
"""

from __future__ import annotations

import math

from ..model.dynamics import GRAVITY_CHOICES
from ..motion.limits import Limits
from ..motion.jerk import DEFAULT_JERK_LIMITS
from ..motion.scaling import TIMINGS
from ..motion.trajectory import SAMPLE_RATE_HZ
from ..planning.samplers import NoFreeSpaceError
from . import options
from . import plan as planning
from .options import positive_float
from .output import EXIT_DONE, EXIT_NO_PATH, EXIT_USAGE, UsageError, as_json, error, finish, save, save_figure
from .schema import TRAJECTORY_KEYS, filled

#: The joint limit flags of ``--timing optimal`` and ``--timing jerk``, what they limit, and their field of
#: :class:`scara.motion.limits.Limits` (the defaults are :data:`scara.motion.jerk.DEFAULT_JERK_LIMITS`, whose
#: first three are :data:`scara.motion.optimal.DEFAULT_LIMITS`); the jerk limit is the jerk timing's only.
LIMIT_FLAGS = (("--qd-max", "speed limits [rad/s]", "qd_max"),
               ("--qdd-max", "acceleration limits [rad/s^2]", "qdd_max"),
               ("--tau-max", "torque limits [N m]", "tau_max"),
               ("--jerk-max", "jerk limits [rad/s^3]", "qddd_max"))
#: The timings that take joint limits, and which of LIMIT_FLAGS' fields each takes.
LIMITED_TIMINGS = {"optimal": ("qd_max", "qdd_max", "tau_max"), "jerk": ("qd_max", "qdd_max", "tau_max", "qddd_max")}


def add_parser(sub) -> None:
    t = sub.add_parser("trajectory", help="plan, then time the path and compute joint motion and torques")
    planning.add_roadmap_options(t)
    t.add_argument("--duration", type=positive_float, default=None,
                   help="total duration [s] (default: from the hand limits 0.25 m/s and 1 m/s^2; quintic only)")
    add_timing_options(t)
    t.add_argument("--gravity", choices=GRAVITY_CHOICES, default="vertical",
                   help="vertical: as published (default); horizontal: a real SCARA")
    t.add_argument("--shortcut", action="store_true", help="shortcut the path (exactly checked) before timing")
    t.add_argument("--rate", type=positive_float, default=SAMPLE_RATE_HZ,
                   help=f"sampling rate of the table [Hz] (default {SAMPLE_RATE_HZ:g})")
    t.add_argument("--csv", metavar="FILE", help="write the table (t, x, y, q, q', q'', tau) to this CSV file")


def add_timing_options(p) -> None:
    """``--timing`` and the joint limit flags (:data:`LIMIT_FLAGS`), for every subcommand that times a path."""
    p.add_argument("--timing", choices=TIMINGS, default="quintic",
                   help="quintic: minimum jerk per edge under the hand (or joint) limits, the paper replication's "
                        "(default); optimal: the shortest motion within joint speed, acceleration and torque "
                        "limits (TOPP-RA); jerk: the shortest within those and a jerk limit (ruckig); each at rest "
                        "at every corner")
    for flag, what, field in LIMIT_FLAGS:
        default = getattr(DEFAULT_JERK_LIMITS, field)
        timings = " and ".join(f"--timing {t}" for t, fields in LIMITED_TIMINGS.items() if field in fields)
        p.add_argument(flag, nargs=2, type=float, metavar=("J1", "J2"), default=None, dest=field,
                       help=f"{timings}: {what} of joints 1 and 2 (default {default[0]:g} {default[1]:g})")


def limits(args):
    """The joint limits (a ``Limits``) of ``--timing optimal`` or ``--timing jerk``, or None for the quintic
    timing. A bad value names its flag, as does a limit the timing does not take or ``--duration`` with a timing
    whose duration is the shortest the limits allow."""
    taken = LIMITED_TIMINGS.get(args.timing, ())
    given = [flag for flag, _, field in LIMIT_FLAGS if getattr(args, field) is not None and field not in taken]
    if given:
        takers = [f"--timing {t}" for t, fields in LIMITED_TIMINGS.items() if _field(given[0]) in fields]
        raise UsageError(f"{given[0]}: applies to {' or '.join(takers)} only"
                         + (" (the quintic timing limits the hand)" if args.timing == "quintic" else ""))
    if not taken:
        return None
    if getattr(args, "duration", None) is not None:
        raise UsageError(f"--duration: applies to --timing quintic only; the {args.timing} timing's duration is "
                         f"the shortest the joint limits allow")
    values = {}
    for flag, what, field in LIMIT_FLAGS:
        if field not in taken:
            continue
        pair = tuple(getattr(args, field) or getattr(DEFAULT_JERK_LIMITS, field))
        try:
            Limits(**{field: pair})  # the library's rule
        except ValueError:
            raise UsageError(f"{flag}: {what} must be positive finite numbers, got "
                             f"{' '.join(f'{v:g}' for v in pair)}") from None
        values[field] = pair
    return Limits(**values)


def _field(flag: str) -> str:
    return next(field for f, _, field in LIMIT_FLAGS if f == flag)


def check_against_problem(args, problem) -> None:
    """What the problem's space cannot do with the flags given: a shortcut; a ``--duration`` for a path that has no
    length."""
    space, sc = problem.space, problem.scenario
    if args.shortcut and not space.shortcuts:
        raise UsageError(f"--shortcut: shortcutting is exact for straight hand edges only; leave it out with "
                         f"--space {space.name}")
    if args.duration is not None and tuple(sc.start) == tuple(sc.goal):
        raise UsageError(f"--duration: the start equals the goal in scenario {sc.name}, so the path has no "
                         f"length and its trajectory lasts zero seconds; leave --duration unset")


def timing_fields(traj, table, timing: str) -> dict:
    """The timing, and for one under joint limits (optimal, jerk) its limits, its solve time, which limit is active
    at each sample of the table (``""``: none within 2 %; the jerk from :func:`scara.motion.jerk.joint_jerk`), the
    share of the samples at which each is, and the share of the time at which none is."""
    if timing not in LIMITED_TIMINGS:
        return {"timing": timing}
    import numpy as np

    from ..motion.jerk import limit_ratios
    from ..motion.limits import active_from_ratios, share_of_time

    lim = traj.scaling.limits
    t = table["t"].to_numpy()
    active = active_from_ratios(limit_ratios(traj, lim, t), len(t))
    names, counts = np.unique(active, return_counts=True)
    limits = {"qd_max_radps": list(lim.qd_max), "qdd_max_radps2": list(lim.qdd_max), "tau_max_nm": list(lim.tau_max)}
    if lim.qddd_max is not None:
        limits["qddd_max_radps3"] = list(lim.qddd_max)
    return {"timing": timing, "limits": limits, "solve_time_s": traj.scaling.solve_time_s,
            "active_limit": active.tolist(), "share_none_active": share_of_time(t, active == ""),
            "active_share": {str(k): int(c) / len(active) for k, c in zip(names, counts) if k}}


def run(args) -> int:
    args.limits = limits(args)
    options.check_planar("trajectory", args.space or options.DEFAULTS["space"])
    settings, problem = planning.prepare(args, [("--csv", args.csv, None)])
    check_against_problem(args, problem)
    from ..motion import report, time_path

    base = {"gravity": args.gravity, "shortcut": args.shortcut, "rate_hz": args.rate, "timing": args.timing}
    try:
        result = planning.solve(args, problem, settings)
    except NoFreeSpaceError as exc:
        s = filled(TRAJECTORY_KEYS, planning.no_free_space_fields(args, problem, exc, command="trajectory") | base)
        return finish(as_json(s) if args.json else planning.text(s, problem), EXIT_NO_PATH)
    plan = planning.fields(args, problem, result, command="trajectory")
    if not result.found:
        s = filled(TRAJECTORY_KEYS, plan | base)
        return finish(as_json(s) if args.json else planning.text(s, problem), EXIT_NO_PATH)
    planning.warn_path(plan)
    path = problem.space.shortcut(result.path) if args.shortcut else result.path
    timing = dict(elbow=args.elbow, gravity=args.gravity, duration_s=args.duration, timing=args.timing,
                  limits=args.limits)
    sc = problem.scenario
    try:
        traj = time_path(problem.geometric_path(path), sc.arm, **timing)
    except ValueError as exc:  # e.g. a nodes-only path that crosses the unreachable disc, a limit it cannot honour
        error(f"cannot time the path: {exc}")
        return EXIT_USAGE
    try:
        table = traj.table(args.rate)
    except ValueError as exc:  # too few samples on the shortest edge, or too many rows
        error(f"--rate: {exc}")
        return EXIT_USAGE
    s = {**plan, **base, **report(traj, table, sc).as_dict(), **timing_fields(traj, table, args.timing),
         "planned_length_m": result.length_m, "planned_points": len(result.path), "points": len(path),
         "samples": len(table), "elbow": args.elbow if problem.space.uses_elbow else None}
    if args.shortcut:  # what the shortcut saved: time the planned path the same way
        try:
            s["planned_duration_s"] = result.trajectory(**timing).duration_s
        except ValueError:  # the planned path itself cannot be timed (a nodes-only path out of reach)
            s["planned_duration_s"] = None
    if args.csv:
        save("--csv", args.csv, lambda: table.to_csv(args.csv, index=False))
        s["csv_file"] = args.csv
    if args.plot:
        title = f"{sc.name}: n = {args.n}, seed {args.seed}, gravity {args.gravity}"

        def draw():
            from ..plots.maps import trajectory_figure  # matplotlib only when a figure is asked for

            return trajectory_figure(table, title, pyplot=False)

        save_figure("--plot", args.plot, draw)
        s["plot_file"] = args.plot
    s = filled(TRAJECTORY_KEYS, s)
    if args.json:
        return finish(as_json({**s, "columns": {c: table[c].to_numpy() for c in table.columns}}), EXIT_DONE)
    return finish(text(s, problem), EXIT_DONE)


def text(s: dict, problem) -> str:
    samples = "1 sample" if s["samples"] == 1 else f"{s['samples']} samples"
    lines = [f"scenario {s['scenario']}, {s['space']} space: path {s['path_length_m']:.4f} m, {s['points']} points, "
             f"{s['duration_s']:.3f} s, {samples} at {s['rate_hz']:g} Hz, gravity {s['gravity']}, "
             f"timing {s['timing']}"]
    if s["timing"] in LIMITED_TIMINGS:
        lim = s["limits"]
        shares = ", ".join(f"{k} {100 * v:.1f} %" for k, v in sorted(s["active_share"].items(), key=lambda kv: -kv[1]))
        jerk = ("" if "qddd_max_radps3" not in lim else
                f", |q'''| <= {lim['qddd_max_radps3'][0]:g}, {lim['qddd_max_radps3'][1]:g} rad/s^3")
        what = "time-optimal (TOPP-RA" if s["timing"] == "optimal" else "jerk-limited (ruckig"
        lines.append(f"{what}, {1000 * s['solve_time_s']:.0f} ms) within |q'| <= "
                     f"{lim['qd_max_radps'][0]:g}, {lim['qd_max_radps'][1]:g} rad/s, |q''| <= "
                     f"{lim['qdd_max_radps2'][0]:g}, {lim['qdd_max_radps2'][1]:g} rad/s^2, |tau| <= "
                     f"{lim['tau_max_nm'][0]:g}, {lim['tau_max_nm'][1]:g} N m{jerk}; active: {shares or 'none'}; "
                     f"none within 2 % for {100 * s['share_none_active']:.1f} % of the time")
    if s["shortcut"]:
        planned = "" if s["planned_duration_s"] is None else f", {s['planned_duration_s']:.3f} s"
        lines.append(f"shortcut from {s['planned_length_m']:.4f} m, {s['planned_points']} points{planned} as planned")
    lines.append(planning.optimum_text(s))
    lines.append(planning.collision_text(s))
    clearance = s["min_obstacle_clearance_m"]
    clearance = ("no obstacles" if clearance is None or not math.isfinite(clearance)
                 else f"clearance {clearance:.4f} m to obstacles")
    lines.append(f"the hand's chord deviation from the polyline through the waypoints: at most "
                 f"{s['hand_chord_deviation_m']:.2e} m (the shape of the path, not a tracking error); {clearance}, "
                 f"{s['min_reach_margin_m']:.4f} m to the reach limits")
    lines.append(f"a link inside an obstacle for {100 * s['link_inside_fraction_of_time']:.1f} % of the motion time "
                 f"(at worst {s['link_inside_max_length_m']:.4f} m of link inside)")
    for key, unit in (("peak_qd_radps", "rad/s"), ("peak_qdd_radps2", "rad/s^2"), ("peak_tau_nm", "N m")):
        lines.append(f"{key}: joint 1 {s[key][0]:.4g}, joint 2 {s[key][1]:.4g} {unit}")
    for key, what in (("csv_file", "csv"), ("plot_file", "plot"), ("saved_roadmap_file", "roadmap")):
        if s.get(key):
            lines.append(f"{what} written to {s[key]}")
    return "\n".join(lines) + "\n"
