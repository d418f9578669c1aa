"""The command line's JSON vocabulary: the keys of each subcommand's ``--json`` object, written once.

Every subcommand prints one strict JSON object (RFC 8259: a non-finite
number is ``null``). Units are in the key names (``_m``, ``_s``, ``_rad``,
``_hz``, ``_nm``, ...) or, where a value's unit depends on the space, in a
key beside it (``state_unit``, ``step_unit``, ``optimum_unit``). An answer
with no path has the same keys as one with a path, with ``null`` where a
path's figure would be. ``docs/cli.md`` lists them with their meaning, and
the tests check every subcommand's output against these tuples.
"""

#: What every planning subcommand reports of its plan (:meth:`scara.planning.query.PlanResult.summary`, plus
#: the scenario, the optimum and the exact check of the path).
PLAN_KEYS = (
    "command", "scenario", "space", "base_xy_m", "found", "reason", "direct", "path", "state_unit",
    "configurations_rad", "start_branch", "goal_branch", "path_length_m", "cost",
    "planner", "n", "k", "k_in_effect", "sampler", "try_direct", "seed",
    "metric", "edge_check", "step", "step_unit", "edge_label", "elbow",
    "roadmap_nodes", "roadmap_edges", "edges_checked", "validity_checks", "searches",
    "plan_time_s", "plan_time_by_phase_s",
    "collides", "collision_depth_m", "collision_check",
    "optimum", "optimum_unit", "optimum_kind", "optimum_skipped", "ratio_to_optimal", "below_optimum",
    "roadmap_file", "saved_roadmap_file", "plot_file",
)

#: ``trajectory``'s keys beyond :data:`PLAN_KEYS`: the timing, the motion's figures
#: (:class:`scara.motion.report.MotionReport`), the optimal timing's limits, and the table's columns.
TRAJECTORY_KEYS = PLAN_KEYS + (
    "timing", "duration_s", "rate_hz", "samples", "gravity", "shortcut", "planned_length_m", "planned_points",
    "planned_duration_s", "points", "hand_chord_deviation_m", "min_obstacle_clearance_m", "min_reach_margin_m",
    "peak_qd_radps", "peak_qdd_radps2", "peak_tau_nm", "link_inside_fraction_of_time", "link_inside_max_length_m",
    "limits", "solve_time_s", "active_limit", "share_none_active", "active_share", "csv_file", "columns",
)

#: ``animate``'s keys; ``motions`` holds one object per space drawn, each with :data:`MOTION_KEYS`.
ANIMATE_KEYS = ("command", "scenario", "found", "gif_file", "frames", "fps", "gif_duration_s", "motion_duration_s",
                "motions")
MOTION_KEYS = PLAN_KEYS + ("duration_s", "link_inside_fraction_of_time", "link_inside_max_length_m")

#: ``simulate``'s keys: the roadmap's settings, the episode's outcome
#: (:meth:`scara.online.simulate.Episode.summary`) and what was written.
SIMULATE_KEYS = (
    "command", "scenario", "space", "planner", "n", "k", "k_in_effect", "sampler", "seed", "metric", "edge_check",
    "step", "step_unit", "elbow", "roadmap_nodes", "roadmap_edges", "static_path_found", "moving_obstacles",
    "reached_goal", "time_to_goal_s", "contacts", "contacts_moving", "contacts_standing", "contacts_between_ticks",
    "min_clearance_m", "min_clearance_between_ticks_m", "obstacle_top_speed_mps", "speed_bound_exceeded_by",
    "warnings",
    "replans", "waited", "wait_time_s", "evasions", "ticks", "rate_hz", "horizon_s", "max_time_s",
    "speed_bound_mps", "update_ms", "phase_ms_median", "search_ms_when_searched", "index_entries",
    "index_build_s", "events", "run_time_s", "csv_file", "gif_file",
)

#: ``sweep``'s keys: the spec, where the table went, and how many runs it holds, new and read back.
SWEEP_KEYS = ("command", "spec_file", "out_file", "csv_file", "runs", "new_runs", "read_runs", "found",
              "run_time_s")

#: What ``task`` reports: the task, its order, cost and durations, and each leg (:mod:`scara.cli.task`).
TASK_KEYS = ("command", "task", "task_file", "scenario", "robot", "found", "reason", "stations", "order_rule",
             "order", "cycle", "metric", "state_unit", "cost", "order_cost", "duration_quintic_s",
             "duration_optimal_s", "duration_jerk_s", "published_cycle_time_s", "legs", "n", "k", "planner", "sampler", "seed",
             "edge_check", "plan_time_s", "csv_file", "gif_file")

#: What ``execute`` reports: what was run, the simulated run's figures (:meth:`scara.execution.run.Execution.summary`)
#: and what was written (:mod:`scara.cli.execute`).
EXECUTE_KEYS = ("command", "target", "kind", "scenario", "task", "space", "robot", "timing", "gravity", "found",
                "reason", "legs", "duration_s", "tracked_duration_s", "settle_time_s", "settle_tolerance_m",
                "max_tip_error_m", "rms_tip_error_m", "max_joint_error", "rms_joint_error", "joint_unit",
                "saturation_time_s", "in_contact", "first_contact_s", "max_contact_depth_m", "deepest_contact_s",
                "deepest_contact_part", "deepest_contact_obstacle", "planned_clearance_m", "planned_payload_kg",
                "payload_kg", "kp", "kd", "gain_unit", "torque_max", "torque_unit", "sim_time_s", "csv_file",
                "gif_file")

#: The keys of each subcommand's JSON object.
SCHEMAS = {"plan": PLAN_KEYS, "trajectory": TRAJECTORY_KEYS, "animate": ANIMATE_KEYS, "simulate": SIMULATE_KEYS,
           "sweep": SWEEP_KEYS, "task": TASK_KEYS, "execute": EXECUTE_KEYS}


def blank(keys) -> dict:
    """Every key of ``keys``, each None: what an answer fills in, so that a missing figure is ``null``."""
    return dict.fromkeys(keys)


def filled(keys, values: dict) -> dict:
    """``values`` in the order of ``keys``, None for a key it lacks; a key outside ``keys`` is a bug (KeyError)."""
    stray = set(values) - set(keys)
    if stray:
        raise KeyError(f"keys outside the schema: {sorted(stray)}")
    return blank(keys) | values
