"""Command line: ``python -m scara plan|trajectory SCENARIO [options]``.

Exit codes: 0 a path was found, 1 no path was found, 2 bad arguments or a
bad scenario (one line on stderr, never a traceback).
"""

from __future__ import annotations

import argparse
import json
import sys

from .model.dynamics import GRAVITY_CHOICES
from .planning.metrics import METRICS
from .planning.prm import DEFAULT_K, plan
from .planning.samplers import SAMPLERS
from .world.scenario import ScenarioError, load_scenario
from .planning.edges import EDGE_CHECKS, DiscreteEdges
from .motion.trajectory import SAMPLE_RATE_HZ

EXIT_FOUND, EXIT_NOT_FOUND, EXIT_USAGE = 0, 1, 2


class UsageError(Exception):
    """Bad command-line input; reported in one line with exit code 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse would print the usage block too
        raise UsageError(message)


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}")
    return value


def _int(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text!r}") from None
    if not (value > 0 and value != float("inf")):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text!r}")
    return value


def _add_plan_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", help="a bundled scenario name (circles, squares) or a path to a .toml file")
    p.add_argument("--n", type=_positive_int, default=100, help="number of roadmap samples (default 100)")
    p.add_argument("--k", type=_positive_int, default=DEFAULT_K, help=f"neighbours per sample (default {DEFAULT_K})")
    p.add_argument("--seed", type=_int, default=0, help="random seed (default 0)")
    p.add_argument("--metric", choices=METRICS, default="euclidean", help="distance, eqs. (8)-(11) (default euclidean)")
    p.add_argument("--sampler", choices=SAMPLERS, default="uniform", help="sample sequence (default uniform)")
    p.add_argument("--edge-check", choices=EDGE_CHECKS, default="exact", help="local planner (default exact)")
    p.add_argument("--step", type=_positive_float, default=DiscreteEdges.DEFAULT_STEP,
                   help=f"step of the discrete edge check [m] (default {DiscreteEdges.DEFAULT_STEP})")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    p.add_argument("--plot", metavar="FILE.png", help="also draw a figure to this file")


def _parser() -> _Parser:
    parser = _Parser(prog="python -m scara", description="SCARA + PRM replication: plan collision-free hand paths.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    p = sub.add_parser("plan", help="build a PRM on a scenario and find a path from its start to its goal")
    _add_plan_options(p)
    t = sub.add_parser("trajectory", help="plan, then time the path and compute joint motion and torques")
    _add_plan_options(t)
    t.add_argument("--duration", type=_positive_float, default=None,
                   help="total duration [s] (default: from the hand limits 0.25 m/s and 1 m/s^2)")
    t.add_argument("--gravity", choices=GRAVITY_CHOICES, default="vertical",
                   help="vertical: as published (default); horizontal: a real SCARA")
    t.add_argument("--elbow", choices=("down", "up"), default="down", help="elbow branch (default down: q2 >= 0)")
    t.add_argument("--shortcut", action="store_true", help="shortcut the path (exactly checked) before timing")
    t.add_argument("--rate", type=_positive_float, default=SAMPLE_RATE_HZ,
                   help=f"sampling rate of the table [Hz] (default {SAMPLE_RATE_HZ:g})")
    t.add_argument("--csv", metavar="FILE", help="write the table (t, x, y, q, q', q'', tau) to this CSV file")
    return parser


def main(argv: list[str] | None = None) -> int:
    try:
        args = _parser().parse_args(argv)
        scenario = load_scenario(args.scenario)
        if args.plot is not None and not args.plot.lower().endswith(".png"):
            raise UsageError(f"--plot: the file name must end in .png, got {args.plot!r}")
    except (UsageError, ScenarioError) as exc:
        print(f"python -m scara: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    return _plan(args, scenario) if args.command == "plan" else _trajectory(args, scenario)


def _plan(args, scenario) -> int:
    from .planning.reference import shortest_path  # imported here: only `plan` needs it

    result = plan(scenario, args.n, args.k, seed=args.seed, metric=args.metric, sampler=args.sampler,
                  edge_check=args.edge_check, step_m=args.step)
    reference = shortest_path(scenario)
    summary = result.summary()
    summary["scenario"] = scenario.name
    summary["optimal_length"] = reference.length_m if reference.found else None
    summary["ratio_to_optimal"] = (
        result.length_m / reference.length_m if result.found and reference.found else None
    )
    if args.plot:
        _headless()
        from .plotting import plan_figure

        fig = plan_figure(scenario, result, reference,
                          title=f"{scenario.name}: n = {args.n}, k = {args.k}, seed {args.seed}, {args.edge_check}")
        fig.savefig(args.plot, dpi=150)
        summary["plot"] = args.plot
    if args.json:
        print(json.dumps(summary))
    else:
        _print_text(summary)
    return EXIT_FOUND if result.found else EXIT_NOT_FOUND


def _trajectory(args, scenario) -> int:
    from .motion.trajectory import report, shortcut, time_path

    result = plan(scenario, args.n, args.k, seed=args.seed, metric=args.metric, sampler=args.sampler,
                  edge_check=args.edge_check, step_m=args.step, elbow=args.elbow)
    if not result.found:
        msg = {"found": False, "scenario": scenario.name, "n_nodes": result.n_nodes, "n_edges": result.n_edges}
        print(json.dumps(msg) if args.json else f"scenario {scenario.name}: no path found")
        return EXIT_NOT_FOUND
    path = shortcut(result.path, scenario) if args.shortcut else result.path
    try:
        traj = time_path(path, scenario.arm, elbow=args.elbow, gravity=args.gravity, duration_s=args.duration)
    except ValueError as exc:  # e.g. a nodes-only path that crosses the unreachable disc
        print(f"python -m scara: error: cannot time the path: {exc}", file=sys.stderr)
        return EXIT_USAGE
    table = traj.table(args.rate)
    summary = {"found": True, "scenario": scenario.name, "shortcut": args.shortcut, "gravity": args.gravity,
               "elbow": args.elbow, "planned_length_m": result.length_m, "planned_points": len(result.path),
               **report(traj, table, scenario).as_dict(), "points": len(path)}
    if args.shortcut:  # what the shortcut saved: time the planned path the same way
        summary["planned_duration_s"] = time_path(result.path, scenario.arm, elbow=args.elbow, gravity=args.gravity,
                                                  duration_s=args.duration).duration_s
    if args.csv:
        table.to_csv(args.csv, index=False)
        summary["csv"] = args.csv
    if args.plot:
        _headless()
        from .plotting import trajectory_figure

        fig = trajectory_figure(table, title=f"{scenario.name}: n = {args.n}, seed {args.seed}, gravity {args.gravity}")
        fig.savefig(args.plot, dpi=150)
        summary["plot"] = args.plot
    if args.json:
        print(json.dumps({**summary, "columns": {c: table[c].tolist() for c in table.columns}}))
    else:
        print(f"scenario {scenario.name}: path {summary['path_length_m']:.4f} m, {len(path)} points, "
              f"{summary['duration_s']:.3f} s, {len(table)} samples at {args.rate:g} Hz, gravity {args.gravity}")
        if args.shortcut:
            print(f"shortcut from {result.length_m:.4f} m, {len(result.path)} points, "
                  f"{summary['planned_duration_s']:.3f} s as planned")
        print(f"hand off the path by at most {summary['max_path_deviation_m']:.2e} m; clearance "
              f"{summary['min_obstacle_clearance_m']:.4f} m to obstacles, {summary['min_reach_margin_m']:.4f} m to the reach limits")
        for key, unit in (("peak_qd_radps", "rad/s"), ("peak_qdd_radps2", "rad/s^2"), ("peak_tau_nm", "N m")):
            print(f"{key}: joint 1 {summary[key][0]:.4g}, joint 2 {summary[key][1]:.4g} {unit}")
        for key in ("csv", "plot"):
            if key in summary:
                print(f"{key} written to {summary[key]}")
    return EXIT_FOUND


def _headless() -> None:
    import matplotlib

    matplotlib.use("Agg")  # the command line only writes files


def _print_text(s: dict) -> None:
    st = s["settings"]
    print(f"scenario {s['scenario']}: n = {st['n']}, k = {st['k']}, seed {s['seed']}, metric {st['metric']}, "
          f"sampler {st['sampler']}, edge check {st['edge_check']}")
    print(f"roadmap: {s['n_nodes']} nodes, {s['n_edges']} edges")
    if s["optimal_length"] is None:
        optimum = "no collision-free path exists"
    else:
        optimum = f"shortest possible {s['optimal_length']:.6f} m"
    if s["found"]:
        ratio = "" if s["ratio_to_optimal"] is None else f" (ratio {s['ratio_to_optimal']:.4f})"
        print(f"path: {len(s['path'])} points, length {s['length']:.6f} m; {optimum}{ratio}")
    else:
        print(f"no path found; {optimum}")
    phases = ", ".join(f"{k} {1e3 * v:.2f}" for k, v in s["seconds_by_phase"].items())
    print(f"time: {1e3 * s['seconds']:.2f} ms ({phases} ms)")
    if "plot" in s:
        print(f"plot written to {s['plot']}")
