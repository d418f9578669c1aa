"""``sweep SPEC.toml``: run a grid of plans (:mod:`scara.study.sweep`), in parallel, into a resumable table.

The table goes to ``--out`` (default: the spec's path with ``.parquet``),
with a CSV of the same stem beside it; a rerun reads it back and runs only
what is missing. The answer (text, or JSON with
:data:`~scara.cli.schema.SWEEP_KEYS`) says how many runs the table holds,
how many were new and how many were read back.
"""

from __future__ import annotations

import time
from pathlib import Path

from . import options
from .output import EXIT_DONE, EXIT_INTERRUPTED, EXIT_WRITE_FAILED, UsageError, as_json, error, finish, warning
from .schema import SWEEP_KEYS, filled


def add_parser(sub) -> None:
    w = sub.add_parser("sweep", help="run a grid of plans described by a TOML spec (scara.study.sweep), "
                                     "in parallel, into a Parquet table (resumable)")
    w.add_argument("spec", metavar="SPEC.toml", help="the sweep spec (format: scara.study.sweep, docs/sweeps.md)")
    w.add_argument("--jobs", type=options.positive_int, default=1, help="worker processes (default 1: in this process)")
    w.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="run on a dask.distributed cluster, e.g. tcp://host:8786 (--jobs is then ignored)")
    w.add_argument("--out", metavar="FILE.parquet", default=None,
                   help="the table to write, and to resume from (default: the spec's path with .parquet); "
                        "a CSV with the same stem is written beside it")
    w.add_argument("--json", action="store_true", help="print one JSON object instead of text")


def run(args) -> int:
    """Check the spec and the outputs, run the grid (resuming from ``--out``), write the table."""
    from ..study.sweep import (KEY_COLUMNS, SchedulerError, SpecError, TableWriteError, csv_path, load_spec,
                               read_table, run_sweep)

    try:
        spec = load_spec(args.spec)
    except SpecError as exc:
        raise UsageError(str(exc)) from None
    if args.out is None:
        spec_path = Path(args.spec)
        args.out = str(spec_path.with_name(spec_path.stem + ".parquet"))
    options.check_output("--out", args.out, ".parquet")
    options.check_output("--out", str(csv_path(args.out)), ".csv")
    try:
        old = read_table(args.out)
    except ValueError as exc:
        raise UsageError(f"--out: {exc}") from None
    read = 0
    if old is not None:
        keys = {run.key for run in spec.runs()}
        stored = [key in keys for key in zip(*(old[c].tolist() for c in KEY_COLUMNS))]
        read, stray = sum(stored), len(stored) - sum(stored)
        if stray:
            warning(f"--out {args.out} holds {stray} rows that are not runs of {args.spec}: the table written "
                    f"in their place leaves them out")
    t0 = time.perf_counter()
    try:
        table = run_sweep(spec, jobs=args.jobs, scheduler=args.scheduler, out=args.out)
    except SchedulerError as exc:
        raise UsageError(str(exc)) from None
    except KeyboardInterrupt:
        error(f"interrupted; the runs done so far are in {args.out}: run the same command again to resume")
        return EXIT_INTERRUPTED
    except TableWriteError as exc:
        error(f"--out: {exc}")
        return EXIT_WRITE_FAILED
    s = filled(SWEEP_KEYS, {"command": "sweep", "spec_file": args.spec, "out_file": args.out,
                            "csv_file": str(csv_path(args.out)), "runs": len(table), "new_runs": len(table) - read,
                            "read_runs": read, "found": int(table["found"].sum()),
                            "run_time_s": time.perf_counter() - t0})
    if args.json:
        return finish(as_json(s), EXIT_DONE)
    return finish(f"{s['runs']} runs ({s['found']} found a path; {s['new_runs']} new, {s['read_runs']} read from "
                  f"{args.out}) in {s['run_time_s']:.1f} s; written to {args.out} and {s['csv_file']}\n", EXIT_DONE)
