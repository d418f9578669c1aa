"""Write ``results/README.md``: every paper figure and table, the file that replicates it,
and the paper's numbers beside ours. Run by ``make reproduce`` after the notebooks.
"""

from __future__ import annotations

import sys

import pandas as pd

from scara.paths import results_dir

FIGURES = [
    ("Fig. 2", "scenario with circular obstacles", "fig02_scenario_circles.png", "01_scenarios"),
    ("Fig. 3", "scenario with square obstacles", "fig03_scenario_squares.png", "01_scenarios"),
    ("Fig. 4", "PRM path, circles, 100 points", "fig04_prm_circles_n100.png", "02_prm_paths"),
    ("Fig. 5", "PRM path, circles, 1000 points", "fig05_prm_circles_n1000.png", "02_prm_paths"),
    ("Fig. 6", "PRM path, squares, 100 points", "fig06_prm_squares_n100.png", "02_prm_paths"),
    ("Fig. 7", "PRM path, squares, 1000 points", "fig07_prm_squares_n1000.png", "02_prm_paths"),
    ("Fig. 8", "joint trajectories, circles", "fig08_joint_angles_circles.png", "03_motion"),
    ("Fig. 9", "joint speeds, circles", "fig09_joint_speeds_circles.png", "03_motion"),
    ("Fig. 10", "joint accelerations, circles", "fig10_joint_accelerations_circles.png", "03_motion"),
    ("Fig. 11", "joint torques, circles", "fig11_torques_circles.png", "03_motion"),
    ("Fig. 12", "joint trajectories, squares", "fig12_joint_angles_squares.png", "03_motion"),
    ("Fig. 13", "joint speeds, squares", "fig13_joint_speeds_squares.png", "03_motion"),
    ("Fig. 14", "joint accelerations, squares", "fig14_joint_accelerations_squares.png", "03_motion"),
    ("Fig. 15", "joint torques, squares", "fig15_torques_squares.png", "03_motion"),
]
EXTRA = [
    ("edge checks side by side (exact, discrete 5 cm, nodes-only)", "edge_checks_*.png", "02_prm_paths"),
    ("collision rate of each edge check over 100 seeds", "collision_rates.csv / .md", "02_prm_paths"),
    ("the four figure runs against the paper", "figs04-07_runs.csv / .md", "02_prm_paths"),
    ("peak and RMS torques, vertical and horizontal gravity", "torque_peaks_*.csv / .md", "03_motion"),
    ("the discussion's figures and tables", "discussion_*", "06_discussion"),
    ("beyond the paper, the whole arm: links inside obstacles along the hand-only plans, the C-space, the "
     "joint-space plans and motions, the grid reference, the base study", "whole_arm_*", "07_whole_arm"),
    ("animations: hand-only and whole-arm plans side by side (`_joint`), the hand-only plan alone (`_hand`)",
     "anim_<map>_joint.gif, anim_<map>_hand.gif", "07_whole_arm"),
    ("beyond the paper, convergence: PRM, PRM* and lazy PRM* with four samplers against the optimum, over n and "
     "seeds; the sweep's runs (Parquet and CSV), summaries, slopes, the paper's claim tested, the narrow passage",
     "convergence_*", "08_convergence"),
    ("beyond the paper, time-optimal motion: the plans timed by TOPP-RA under joint speed, acceleration and "
     "torque limits against the quintic timing; the joints against their limits, the phase plane, the ratios "
     "over 20 plans", "time_optimal_*", "09_time_optimal"),
    ("beyond the paper, online replanning around moving obstacles (dynamic roadmap): the bundled moving scenarios "
     "online and with the obstacle frozen, their clearances, update times and motion times",
     "online_cases.*, online_clearance.png, online_update_times.png, online_motion_time.png", "10_online"),
    ("animations of the online episodes: the roadmap, blocked edges (flashing red as they are blocked), the moving "
     "obstacle, the plan and the arm", "anim_online_<scenario>.gif, anim_online_circles_crossing_joint.gif",
     "10_online"),
    ("online episode tables: 100 random crossing episodes per map and speed set, one row each (Parquet and CSV), "
     "and the shares that reach the goal, wait and are run into", "online_episodes.*, online_shares.*", "10_online"),
    ("online episodes with the offline timing's slower hand limits (0.25 m/s, 1 m/s^2): the arm cannot always "
     "evade", "online_slow_arm.*, online_slow_arm_episodes.*", "10_online"),
    ("a few online episodes of the whole arm in the joint space", "online_joint.*, online_joint_episodes.*",
     "10_online"),
    ("beyond the paper, the four-axis robot in a 3-D cell: the bundled robots (what is read and what estimated), "
     "lifting over a low fixture against going round it, with the grid reference", "cell_robots.*, "
     "cell_lift_or_around.*, fig_cell_lift_squares.png, fig_cell_around_squares.png", "11_cell"),
    ("the cell's C-space in (q1, q2) slices at five shaft positions", "fig_cell_slices.png", "11_cell"),
    ("the standard cycle (25 mm up, 305 mm across, 25 mm down, and back) for each bundled robot, beside its "
     "published figure where one was read", "cell_standard_cycle.*", "11_cell"),
    ("a pick-and-place task: its legs, its optimized order against the best (brute force), its motion as a GIF "
     "and as a self-contained interactive 3-D page", "cell_pick_place_legs.*, cell_pick_place_order.*, "
     "fig_cell_pick_place.gif, cell_pick_place.html", "11_cell"),
    ("beyond the paper, jerk-limited timing (ruckig): one path under the quintic, time-optimal and jerk-limited "
     "timings (q and its first three derivatives), every limit at 1 kHz on every bundled plan, the price of "
     "smoothness", "fig_exec_timings.png, exec_jerk_limits.*, exec_smoothness.*, exec_smoothness_scan.*",
     "12_execution"),
    ("MuJoCo as the judge: its inverse dynamics against ours, every bundled plan run at 1 kHz (tracking, "
     "saturation, contacts beside the planned clearance), an unplanned payload, the tool tip's error over time",
     "exec_inverse_dynamics.*, exec_runs.*, exec_payload.*, fig_exec_tracking.png", "12_execution"),
    ("the standard cycle time-optimal, jerk-limited and as tracked in MuJoCo with the rated payload, with the "
     "limit that binds (no published figure read); a pick-and-place task drawn from the simulated state",
     "exec_standard_cycle.*, fig_exec_pick_place.gif", "12_execution"),
]


def build() -> str:
    out = results_dir()
    lines = ["# Results", "",
             "Written by `make reproduce` (never by hand): every figure and table of the paper, regenerated by the",
             "notebooks in `notebooks/`, with the paper's numbers beside ours. Timings depend on the machine;",
             "everything else is identical from run to run.", "",
             "## Figures", "", "| paper | shows | file | notebook |", "|---|---|---|---|"]
    for fig, what, name, nb in FIGURES:
        mark = "" if (out / name).is_file() else " (missing)"
        lines.append(f"| {fig} | {what} | [{name}]({name}){mark} | `notebooks/{nb}.ipynb` |")
    lines += ["", "## Tables 1-2", ""]
    for number, name in ((1, "circles"), (2, "squares")):
        path = out / f"table{number}_{name}.csv"
        if not path.is_file():
            lines.append(f"Table {number} ({name}): missing, run `make reproduce`.")
            continue
        t = pd.read_csv(path)
        lines += [f"Table {number}, {name} map ([CSV](table{number}_{name}.csv), [Markdown](table{number}_{name}.md)):", "",
                  "| n | paper: mean time [s] | ours: mean time [ms] (std) | speed-up | paper: length [m] | "
                  "ours: mean length [m] (std) | figure run [m] | ours / optimum | runs found / colliding |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for _, r in t.iterrows():
            lines.append(
                f"| {r['n']} | {r['paper_mean_s']:.6f} | {r['mean_ms']:.2f} ({r['std_ms']:.2f}) | {r['speed_up']:.0f}x | "
                f"{r['paper_length_m']:.5f} | {r['length_mean_m']:.5f} ({r['length_std_m']:.5f}) | "
                f"{r['length_figure_run_m']:.5f} | {r['ratio_to_optimum_mean']:.4f} | "
                f"{r['found']}/{r['runs']} / {r['colliding_runs']} |")
        lines.append("")
    rates = out / "collision_rates.csv"
    if rates.is_file():
        t = pd.read_csv(rates)
        lines += ["## Colliding paths by edge check (100 seeds each)", "",
                  "| map | n | edge check | found | colliding | median depth [mm] |", "|---|---|---|---|---|---|"]
        for _, r in t.iterrows():
            lines.append(f"| {r['map']} | {r['n']} | {r['edge_check']} | {r['found']} | {r['colliding']} | "
                         f"{r['median_depth_mm']:.3g} |")
        lines.append("")
    lines += ["## Beyond the paper", "", "| shows | files | notebook |", "|---|---|---|"]
    lines += [f"| {what} | `{name}` | {nb} |" for what, name, nb in EXTRA]
    return "\n".join(lines) + "\n"


def main() -> int:
    text = build()
    (results_dir() / "README.md").write_text(text, encoding="utf-8")
    missing = text.count("(missing)") + text.count("missing, run")
    print(f"wrote results/README.md ({missing} missing)")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
