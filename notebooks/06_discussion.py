# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3 (ipykernel)
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 6. Discussion: what the paper gets wrong, and what we chose
#
# Every point of `REPLICATION_NOTES.md`, each shown with numbers that the code
# below computes (none is typed in): the reach of the published points and the
# base placement (1), eq. (1) (2), eqs. (6)-(7) against a symbolic derivation
# of eqs. (4)-(5) (3), gravity (4), the overlapping circles (5), the path
# lengths of Tables 1-2 against the exact optimum (6), where collisions come
# from (7), the narrow passage of the squares map (8), and the choices the
# paper leaves open. A summary table closes the notebook.
#
# Seeds: one generator for the random configurations of point 2 (below);
# every PRM run is seeded by its own seed, listed where it is used.

# %%
import dataclasses
import inspect

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import scara
from scara.model import symbolic
from scara.model.dynamics import PAPER_PRINTED_COEFFICIENTS, gravity_torque, model_coefficients, paper_printed_torques
from scara.model.dynamics import torques_from_coefficients
from scara.replication.experiments import COARSE_STEP_M, FIGURE_SEED, PAPER_TABLES, TABLE_SEEDS, collides, collision_rates
from scara.replication.experiments import figure_motion, path_penetration_m, save_figure, save_table
from scara.plotting import draw_path, draw_scenario

rng = np.random.default_rng(6)  # the random configurations of point 2
circles = scara.load_scenario("circles")
squares = scara.load_scenario("squares")
MAPS = {"circles": circles, "squares": squares}
ARM = scara.PAPER_ARM  # base at the origin
optimum = {name: scara.shortest_path(sc) for name, sc in MAPS.items()}
print({name: round(ref.length_m, 6) for name, ref in optimum.items()})

# %% [markdown]
# ## 1. The published start and goal points are out of reach from the origin
#
# A base at the origin reaches only the annulus `|L1 - L2| <= r <= L1 + L2`.
# Eq. (2) takes the arccos of `(Px^2 + Py^2 - L1^2 - L2^2) / (2 L1 L2)`, which
# exceeds 1 beyond the outer circle: numpy returns NaN there, MATLAB (and
# numpy on a complex argument) a complex angle.

# %%
rows = []
for name, sc in MAPS.items():
    for label, p in (("start", sc.start), ("goal", sc.goal)):
        px, py = p
        arg = (px**2 + py**2 - ARM.l1_m**2 - ARM.l2_m**2) / (2 * ARM.l1_m * ARM.l2_m)
        rows.append({"map": name, "point": label, "x [m]": px, "y [m]": py,
                     "r from origin [m]": round(float(np.hypot(px, py)), 4),
                     "eq. (2) arccos argument": round(arg, 4),
                     "reachable from origin": bool(scara.is_reachable(p, ARM)),
                     "eq. (2) as complex [rad]": "{0.real:.4f} {0.imag:+.4f}j".format(np.arccos(complex(arg))),
                     "r from our base [m]": round(float(scara.model.arm.distance_from_base(p, sc.arm)), 4)})
reach = pd.DataFrame(rows)
print(f"reachable annulus: {ARM.r_min_m:.3g} m <= r <= {ARM.r_max_m:.3g} m")
print("wrote", save_table(reach, "discussion_reach"))
reach

# %%
out_of_reach = reach[~reach["reachable from origin"]]
assert list(zip(out_of_reach["map"], out_of_reach["point"])) == [("circles", "start"), ("squares", "start"),
                                                                  ("squares", "goal")]
assert (out_of_reach["eq. (2) arccos argument"] > 1).all()
assert reach.loc[0, "r from origin [m]"] == 0.8062 and reach.loc[2, "r from origin [m]"] == 0.8286
assert (reach["r from our base [m]"].between(ARM.r_min_m, ARM.r_max_m)).all()

# %% [markdown]
# ### The bases we chose, and why
#
# The paper never says where the base stands. The scenario files give our
# base and the reason (one rule for both maps).

# %%
for name, sc in MAPS.items():
    print(f"{name}: base {sc.arm.base_xy_m} m\n  {sc.base_reason}\n")

# %% [markdown]
# ### "Obvious" placements fail
#
# For each candidate base: is the base itself inside an obstacle, are the
# start and goal within reach, and does the exact shortest path *with* the
# reach limits (`scara.shortest_path` on the scenario with the base moved)
# equal the optimum *without* them (a huge arm standing far away)? Where it
# does not, the unconstrained optimum crosses the unreachable inner disc
# (`r < 0.05 m`) or leaves the outer circle (`r > 0.65 m`); its distance range
# from the candidate base is shown. The circles map is symmetric about
# x = 0.4 m and has two equally short optimal paths (left and right of the
# circles); the range is given for the better of the two. "margin" is how far
# the constrained shortest path stays from both reach limits, the quantity
# our rule maximises.

# %%
unlimited_arm = scara.Arm(l1_m=100.0, l2_m=99.0, base_xy_m=(-10.0, -10.0))  # reaches 1 m to 199 m: the whole map
placement_rows = []
free_paths = {}
for name, sc in MAPS.items():
    free = scara.shortest_path(dataclasses.replace(sc, arm=unlimited_arm))
    free_paths[name] = free
    pts = free.points(step_m=1e-4)
    mirrored = pts * [-1.0, 1.0] + [0.8, 0.0]  # the circles' other optimum (x -> 0.8 - x)
    variants = [pts, mirrored] if name == "circles" else [pts]
    midpoint = tuple(round(v, 4) for v in (np.add(sc.start, sc.goal) / 2).tolist())
    candidates = [("origin", (0.0, 0.0)), ("centre of the bounds / map", (0.4, 0.4)),
                  ("midpoint of start and goal", midpoint), ("middle of the bottom side", (0.4, 0.0)),
                  ("middle of the left side", (0.0, 0.4)), ("middle of the right side", (0.8, 0.4)),
                  ("middle of the top side", (0.4, 0.8)), ("our base", sc.arm.base_xy_m)]
    for label, base in candidates:
        if any(row["map"] == name and row["base [m]"] == tuple(map(float, base)) for row in placement_rows):
            continue  # the circles' midpoint of start and goal is the centre of the map
        moved = dataclasses.replace(sc, arm=sc.arm.at(base))
        ends_ok = bool(np.all(scara.is_reachable(np.array([sc.start, sc.goal]), moved.arm)))
        ref = scara.shortest_path(moved)
        ranges = [scara.model.arm.distance_from_base(v, moved.arm) for v in variants]
        violation = [max(ARM.r_min_m - r.min(), r.max() - ARM.r_max_m) for r in ranges]
        best = ranges[int(np.argmin(violation))]
        if ref.found:
            r_ref = scara.model.arm.distance_from_base(ref.points(step_m=1e-4), moved.arm)
            margin = round(float(min(r_ref.min() - ARM.r_min_m, ARM.r_max_m - r_ref.max())), 4) + 0.0  # no -0.0
        else:
            margin = np.nan
        inside = bool(sc.in_collision(np.array(base)))
        if inside:
            verdict = "base inside an obstacle"
        elif not ends_ok:
            verdict = "start or goal out of reach"
        elif not ref.found:
            verdict = "no reachable path"
        elif ref.length_m > free.length_m + 1e-9:
            verdict = "optimum " + ("crosses the inner disc" if best.min() < ARM.r_min_m else "leaves the outer circle")
        else:
            verdict = "ok"
        placement_rows.append({"map": name, "candidate": label, "base [m]": tuple(float(v) for v in base),
                               "base in obstacle": inside, "start and goal reachable": ends_ok,
                               "path with reach limits [m]": round(ref.length_m, 6) if ref.found else np.inf,
                               "optimum without limits [m]": round(free.length_m, 6),
                               "its r min [m]": round(float(best.min()), 4), "its r max [m]": round(float(best.max()), 4),
                               "margin [m]": margin, "verdict": verdict})
placements = pd.DataFrame(placement_rows)
print("wrote", save_table(placements, "discussion_base_placements"))
placements

# %%
verdict = placements.set_index(["map", "candidate"])["verdict"]
assert verdict["circles", "origin"] == verdict["squares", "origin"] == "start or goal out of reach"
assert verdict["circles", "centre of the bounds / map"] == "base inside an obstacle"
assert verdict["squares", "centre of the bounds / map"] == "optimum crosses the inner disc"
assert verdict["circles", "our base"] == verdict["squares", "our base"] == "ok"
our_margin = placements[placements["candidate"] == "our base"]["margin [m]"].to_numpy()
outside = placements[~placements["base in obstacle"]]
assert (outside.groupby("map", sort=False)["margin [m]"].max().to_numpy() == our_margin).all()  # best of these
print((placements["verdict"] != "ok").sum(), "of", len(placements), "candidate placements fail")

# %% [markdown]
# Two failures drawn: the circles with the base at the origin (the start lies
# outside the dashed outer reach circle), and the squares with the base at the centre
# of the map, where the unconstrained optimum (dashed) runs through the
# unreachable inner disc and the reachable shortest path (solid) must detour.

# %%
fig, axes = plt.subplots(1, 2, figsize=(11, 5.5))
for ax, (name, base) in zip(axes, (("circles", (0.0, 0.0)), ("squares", (0.4, 0.4)))):
    moved = dataclasses.replace(MAPS[name], arm=MAPS[name].arm.at(base))
    draw_scenario(ax, moved, title=f"{name}, base at {base}")
    draw_path(ax, free_paths[name].points(), color="tab:purple", linewidth=1.2, linestyle="--",
              label=f"optimum without reach limits {free_paths[name].length_m:.4f} m")
    ref = scara.shortest_path(moved)
    if ref.found:
        draw_path(ax, ref.points(), label=f"shortest reachable path {ref.length_m:.4f} m")
    ax.set_xlim(-0.15, 0.95)
    ax.set_ylim(-0.15, 0.95)
    ax.legend(loc="upper right", fontsize=7)
fig.tight_layout()
print("wrote", save_figure(fig, "discussion_base_placements.png"))
plt.show()

# %% [markdown]
# ## 2. Eq. (1): a sign error and a lost quadrant
#
# Printed: `t1 = arctan[(Py k1 - Px k2) / (Px k1 - Py k2)]`; correct:
# `t1 = atan2(Py k1 - Px k2, Px k1 + Py k2)`, with `k1 = L1 + L2 cos t2` and
# `k2 = L2 sin t2` (`scara.model.arm.paper_eq1_q1` keeps the printed form). First
# the example of the notes, then many random configurations (elbow-down
# branch, `q2` in `[0, pi]`, base at the origin).

# %%
q_example = np.array([0.7, 0.9])
xy_example = scara.forward_kinematics(q_example, ARM)
printed_q1 = float(scara.model.arm.paper_eq1_q1(xy_example, q_example[1], ARM))
ours_q1 = float(scara.inverse_kinematics(xy_example, ARM, elbow="down")[0])
print(f"t = {tuple(q_example.tolist())} rad -> hand {np.round(xy_example, 5)} m -> printed eq. (1): {printed_q1:.2f} rad, "
      f"ours: {ours_q1:.2f} rad")
assert round(printed_q1, 2) == 1.50 and round(ours_q1, 2) == 0.70

# %%
N_CONFIGS = 100_000
q_rand = np.column_stack([rng.uniform(-np.pi, np.pi, N_CONFIGS), rng.uniform(0.0, np.pi, N_CONFIGS)])
xy_rand = scara.forward_kinematics(q_rand, ARM)
q1_printed = scara.model.arm.paper_eq1_q1(xy_rand, q_rand[:, 1], ARM)
err_printed = np.abs(np.angle(np.exp(1j * (q1_printed - q_rand[:, 0]))))  # wrapped to [0, pi]
k1 = ARM.l1_m + ARM.l2_m * np.cos(q_rand[:, 1])
k2 = ARM.l2_m * np.sin(q_rand[:, 1])
q1_sign_fixed = np.arctan((xy_rand[:, 1] * k1 - xy_rand[:, 0] * k2) / (xy_rand[:, 0] * k1 + xy_rand[:, 1] * k2))
err_sign_fixed = np.abs(np.angle(np.exp(1j * (q1_sign_fixed - q_rand[:, 0]))))
err_ours = np.abs(np.angle(np.exp(1j * (scara.inverse_kinematics(xy_rand, ARM)[:, 0] - q_rand[:, 0]))))
hand_err = np.hypot(*(scara.forward_kinematics(np.column_stack([q1_printed, q_rand[:, 1]]), ARM) - xy_rand).T)
eq1_stats = pd.DataFrame([
    {"formula": name, "configurations": N_CONFIGS, "correct (< 1e-9 rad) %": round(100 * float(np.mean(e < 1e-9)), 3),
     "off by pi %": round(100 * float(np.mean(np.abs(e - np.pi) < 1e-9)), 3),
     "median error [rad]": round(float(np.median(e)), 4), "max error [rad]": round(float(np.max(e)), 4)}
    for name, e in (("printed eq. (1)", err_printed), ("sign fixed, one-argument arctan", err_sign_fixed),
                    ("ours: atan2, sign fixed", err_ours))])
print(f"printed eq. (1): hand misplaced by {np.median(hand_err):.4f} m (median), more than 1 mm in "
      f"{100 * np.mean(hand_err > 1e-3):.2f} % of the configurations")
print("wrote", save_table(eq1_stats, "discussion_eq1_errors"))
eq1_stats

# %%
assert eq1_stats.loc[0, "correct (< 1e-9 rad) %"] < 1  # the printed formula is almost never right
assert 40 < eq1_stats.loc[1, "correct (< 1e-9 rad) %"] < 60  # fixing the sign alone: right in half the cases
assert eq1_stats.loc[1, "correct (< 1e-9 rad) %"] + eq1_stats.loc[1, "off by pi %"] == 100  # ... else off by pi
assert eq1_stats.loc[2, "max error [rad]"] < 1e-9

# %% [markdown]
# The error of the printed eq. (1) over the whole joint space (elbow-down
# branch): it is zero only along isolated curves.

# %%
g1, g2 = np.meshgrid(np.linspace(-np.pi, np.pi, 361), np.linspace(0.0, np.pi, 181))
grid_q = np.stack([g1, g2], -1)
grid_xy = scara.forward_kinematics(grid_q, ARM)
grid_err = np.abs(np.angle(np.exp(1j * (scara.model.arm.paper_eq1_q1(grid_xy, g2, ARM) - g1))))
fig, ax = plt.subplots(figsize=(7, 3.8))
im = ax.pcolormesh(g1, g2, grid_err, shading="auto", cmap="viridis")
fig.colorbar(im, ax=ax, label="|printed eq. (1) - q1| [rad]")
ax.plot(*q_example, "r*", markersize=10, label=f"t = {tuple(q_example.tolist())}: printed {printed_q1:.2f} rad")
ax.set_xlabel("q1 [rad]")
ax.set_ylabel("q2 [rad]")
ax.set_title("Error of eq. (1) as printed (base at the origin)")
ax.legend(loc="lower left", fontsize=8)
fig.tight_layout()
print("wrote", save_figure(fig, "discussion_eq1_error_map.png"))
plt.show()

# %% [markdown]
# ## 3. Eqs. (6)-(7) against a symbolic derivation of eqs. (4)-(5)
#
# `scara.symbolic` derives the torques with sympy from the energies of the
# point-mass model (m1 at the elbow, m2 at the hand, massless links; gravity
# along -y), by `tau_i = d/dt dL/dq_i' - dL/dq_i`, and reads off the
# coefficient of every term of eqs. (6)-(7). This is independent of
# `scara.dynamics`, whose hand-written coefficients it must match.

# %%
tau1_sym, tau2_sym = symbolic.lagrange_torques("vertical")
print("tau1 =", tau1_sym)
print("tau2 =", tau2_sym)
formulas = symbolic.symbolic_coefficients("vertical")
ours = symbolic.numeric_coefficients(ARM)
swapped = symbolic.swapped_l1_l2_coefficients(ARM)
hand_written = model_coefficients(ARM)
assert all(abs(ours[key] - hand_written[key]) < 1e-12 for key in ours)

# %%
coeff_rows = []
for key, printed in PAPER_PRINTED_COEFFICIENTS.items():
    value = ours[key]
    coeff_rows.append({"term": key, "formula": str(formulas[key]), "symbolic": round(value, 6), "printed": printed,
                       "printed - symbolic": round(printed - value, 6),
                       "symbolic truncated": float(np.trunc(value * 1000) / 1000),
                       "symbolic rounded": round(value, 3),
                       "l2 in place of l1, truncated": float(np.trunc(swapped[key] * 1000) / 1000),
                       "misprint": abs(printed - value) >= 1e-3})
coefficients = pd.DataFrame(coeff_rows)
print("wrote", save_table(coefficients, "discussion_eq6_coefficients"))
coefficients

# %%
misprints = coefficients[coefficients["misprint"]]
correct = coefficients[~coefficients["misprint"]]
assert list(misprints["term"]) == ["tau1_S2_q1d_q2d", "tau1_S2_q2d2"]
assert list(misprints["symbolic"]) == [-0.89817, -0.449085] and list(misprints["printed"]) == [-0.769, -0.384]
assert (correct["printed"] == correct["symbolic truncated"]).all()  # the other eleven: truncated ...
not_rounded = correct[correct["printed"] != correct["symbolic rounded"]]
assert len(not_rounded) == 3  # ... not rounded: m2 l2^2 = 0.38493 is printed 0.384, three times
assert (misprints["printed"] == misprints["l2 in place of l1, truncated"]).all()
print(f"{len(misprints)} misprints: {', '.join(misprints['term'])}")
print(f"truncated, not rounded: {', '.join(not_rounded['term'])} ({not_rounded['symbolic'].iloc[0]} printed "
      f"{not_rounded['printed'].iloc[0]}); the misprints equal the formulas with l2 in place of l1 "
      f"({', '.join(str(formulas[k].subs(symbolic.l1, symbolic.l2)) for k in misprints['term'])})")

# %% [markdown]
# ### What the misprints cost along the paper's figure trajectories
#
# The figure runs of notebooks 03-04 (`scara.replication.experiments.figure_motion`:
# n = 100, `FIGURE_SEED`, timed by `scara.trajectory.time_path` with its
# defaults, sampled at 1 kHz) on both maps. The torque
# of eqs. (6)-(7) as printed is compared with the model's, split into the
# part due to the two misprints and the part due to truncation. Since the
# misprinted terms are velocity products, the error grows with the square of
# the speed: the same paths timed four times faster are shown too.

# %%
figure = {name: figure_motion(sc) for name, sc in MAPS.items()}  # plan result, trajectory, tables by gravity
figure_runs = {name: f[0] for name, f in figure.items()}
motion = {(name, gravity): table for name, f in figure.items() for gravity, table in f[2].items()}
assert all(r.seed == FIGURE_SEED and r.found for r in figure_runs.values())
only_misprints = dict(model_coefficients(ARM), **{k: PAPER_PRINTED_COEFFICIENTS[k] for k in misprints["term"]})
only_truncation = {k: float(np.trunc(v * 1000) / 1000) for k, v in model_coefficients(ARM).items()}
err_rows = []
for name, sc in MAPS.items():
    slow = figure[name][1]
    for speed, traj in (("as timed", slow),
                        ("4x faster", scara.trajectory.time_path(figure_runs[name].path, sc.arm,
                                                                 duration_s=slow.duration_s / 4))):
        tab = traj.table()
        q, qd, qdd = (tab[list(c)].to_numpy() for c in (("q1", "q2"), ("q1d", "q2d"), ("q1dd", "q2dd")))
        model = tab[["tau1", "tau2"]].to_numpy()
        peak = np.abs(model).max(axis=0)
        for label, tau in (("printed eqs. (6)-(7)", paper_printed_torques(q, qd, qdd)),
                           ("two misprints only", torques_from_coefficients(q, qd, qdd, only_misprints)),
                           ("truncation only", torques_from_coefficients(q, qd, qdd, only_truncation))):
            e = tau - model
            for j in (0, 1):
                err_rows.append({"map": name, "timing": speed, "duration [s]": round(traj.duration_s, 4),
                                 "torque": label, "joint": j + 1, "peak model torque [N m]": round(peak[j], 4),
                                 "max error [N m]": round(float(np.abs(e[:, j]).max()), 5),
                                 "RMS error [N m]": round(float(np.sqrt(np.mean(e[:, j] ** 2))), 5),
                                 "max error [% of peak]": round(float(100 * np.abs(e[:, j]).max() / peak[j]), 4)})
torque_error = pd.DataFrame(err_rows)
print("wrote", save_table(torque_error, "discussion_torque_error"))
torque_error

# %%
printed_err = torque_error[(torque_error["torque"] == "printed eqs. (6)-(7)") & (torque_error["timing"] == "as timed")]
assert (printed_err["max error [% of peak]"] < 1).all()  # small at these speeds ...
misprint_tau1 = torque_error[(torque_error["torque"] == "two misprints only") & (torque_error["joint"] == 1)]
fast = misprint_tau1.loc[misprint_tau1["timing"] == "4x faster", "max error [N m]"].to_numpy()
ratio = fast / misprint_tau1.loc[misprint_tau1["timing"] == "as timed", "max error [N m]"].to_numpy()
assert np.all((ratio > 12) & (ratio < 20))  # ... and it grows with the square of the speed (16x)
only_tau2 = torque_error[(torque_error["torque"] == "two misprints only") & (torque_error["joint"] == 2)]
assert (only_tau2["max error [N m]"] == 0).all()  # the misprints are in eq. (6) only
print("joint-1 misprint error grows by", np.round(ratio, 2), "(circles, squares) when the speed is 4x")

# %% [markdown]
# ## 4. Gravity: vertical (as published) against horizontal (a real SCARA)
#
# Along the same figure trajectories: peak and RMS torque per joint with
# gravity in the plane of motion (eqs. (4)-(7)) and without it, and the share
# of the published (vertical) torque that is gravity, `G(q)` of eq. (3).

# %%
grav_rows = []
for name in MAPS:
    vert, horiz = motion[name, "vertical"], motion[name, "horizontal"]
    g_part = gravity_torque(vert[["q1", "q2"]].to_numpy(), MAPS[name].arm, "vertical")
    for j in (1, 2):
        tv, th, gj = vert[f"tau{j}"].to_numpy(), horiz[f"tau{j}"].to_numpy(), g_part[:, j - 1]
        peak_v, peak_h = float(np.abs(tv).max()), float(np.abs(th).max())
        rms_v, rms_h, rms_g = (float(np.sqrt(np.mean(x**2))) for x in (tv, th, gj))
        grav_rows.append({"map": name, "joint": j, "peak vertical [N m]": round(peak_v, 4),
                          "peak horizontal [N m]": round(peak_h, 4), "RMS vertical [N m]": round(rms_v, 4),
                          "RMS horizontal [N m]": round(rms_h, 4), "RMS of G(q) alone [N m]": round(rms_g, 4),
                          "horizontal / vertical, peak [%]": round(100 * peak_h / peak_v, 2),
                          "horizontal / vertical, RMS [%]": round(100 * rms_h / rms_v, 2)})
gravity_table = pd.DataFrame(grav_rows)
print("wrote", save_table(gravity_table, "discussion_gravity"))
gravity_table

# %%
assert np.allclose(motion["circles", "vertical"]["tau1"] - motion["circles", "horizontal"]["tau1"],
                   gravity_torque(motion["circles", "vertical"][["q1", "q2"]].to_numpy(), circles.arm)[:, 0])
assert (gravity_table["RMS horizontal [N m]"] < gravity_table["RMS vertical [N m]"]).all()
assert (gravity_table.loc[gravity_table["joint"] == 2, "horizontal / vertical, RMS [%]"] < 10).all()
sq_run = scara.trajectory.report(figure["squares"][1], motion["squares", "vertical"], squares)
print(f"squares figure run: nearest approach to a reach limit {sq_run.min_reach_margin_m * 1e3:.2f} mm, "
      f"peak |q1'| {sq_run.peak_qd_radps[0]:.3f} rad/s, peak |q1''| {sq_run.peak_qdd_radps2[0]:.2f} rad/s^2")

# %% [markdown]
# Gravity dominates the published torques: without it, what remains of the
# joint-2 torque is a few per cent. The squares' figure run is the exception
# for joint 1: its PRM path passes a few millimetres outside the unreachable
# inner disc (printed above), where the arm is nearly folded (q2 close to pi)
# and joint 1 must swing fast, so inertia there rivals gravity. Our base keeps
# the exact *shortest* path well inside both reach limits (point 1); a PRM
# path, made of random nodes, need not stay there.

# %%
fig, axes = plt.subplots(3, 2, figsize=(11, 8), sharex="col")
for col, name in enumerate(MAPS):
    vert, horiz = motion[name, "vertical"], motion[name, "horizontal"]
    qv = [vert[list(c)].to_numpy() for c in (("q1", "q2"), ("q1d", "q2d"), ("q1dd", "q2dd"))]
    printed_tau = paper_printed_torques(*qv)
    for row, j in enumerate((1, 2)):
        ax = axes[row, col]
        ax.plot(vert["t"], vert[f"tau{j}"], label="model, vertical (eqs. (4)-(5))")
        ax.plot(vert["t"], printed_tau[:, j - 1], "--", label="printed eqs. (6)-(7)")
        ax.plot(horiz["t"], horiz[f"tau{j}"], ":", label="model, horizontal")
        ax.set_ylabel(rf"$\tau_{j}$ [N m]")
        ax.grid(alpha=0.3)
        ax.set_title(f"{name}, joint {j}")
    ax = axes[2, col]
    for j in (1, 2):
        ax.plot(vert["t"], printed_tau[:, j - 1] - vert[f"tau{j}"], label=f"joint {j}")
    ax.set_ylabel("printed - model [N m]")
    ax.set_xlabel("t [s]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
axes[0, 0].legend(fontsize=7)
fig.tight_layout()
print("wrote", save_figure(fig, "discussion_torques.png"))
plt.show()

# %% [markdown]
# ## 5. The two circles overlap
#
# Radius 0.2 m each, centres 0.2 m apart: the discs overlap in a lens, and
# together form a single obstacle. No path passes between them.

# %%
c1, c2 = circles.obstacles
centre_distance = float(np.hypot(*np.subtract(c2.center, c1.center)))
half_chord = float(np.sqrt(c1.radius**2 - (centre_distance / 2) ** 2))
union_x = (min(c1.bbox[0], c2.bbox[0]), max(c1.bbox[1], c2.bbox[1]))
mid = np.add(c1.center, c2.center) / 2
lens = np.column_stack([np.full(199, mid[0]), mid[1] + np.linspace(-half_chord, half_chord, 201)[1:-1]])
print(f"centre distance {centre_distance:.4g} m < sum of radii {c1.radius + c2.radius:.4g} m; "
      f"the circles cross at ({mid[0]:.4g}, {mid[1]:.4g} +- {half_chord:.5f}) m; the union spans x from {union_x[0]:.4g} to "
      f"{union_x[1]:.4g} m")
assert centre_distance < c1.radius + c2.radius
assert np.allclose(union_x, (0.1, 0.7))
assert np.all(c1.contains(lens) & c2.contains(lens))  # the lens between the centres is inside both

# %% [markdown]
# ## 6. Path lengths of Tables 1-2 against the exact optimum
#
# A PRM path is a polyline in free space, so its length can only approach the
# exact shortest collision-free length from above. A reported length below
# the optimum proves a collision (or a different map).

# %%
length_rows = []
for _, row in PAPER_TABLES.iterrows():
    sc = MAPS[row["map"]]
    opt = optimum[row["map"]].length_m
    straight = float(np.hypot(*np.subtract(sc.goal, sc.start)))
    length_rows.append({"map": row["map"], "n": row["n"], "paper length [m]": row["paper_length_m"],
                        "exact optimum [m]": round(opt, 6), "paper / optimum": round(row["paper_length_m"] / opt, 4),
                        "straight line [m]": round(straight, 6),
                        "paper says it collides": bool(row["paper_says_collides"]),
                        "shorter than optimum: must collide": bool(row["paper_length_m"] < opt)})
paper_lengths = pd.DataFrame(length_rows)
print("wrote", save_table(paper_lengths, "discussion_paper_lengths"))
paper_lengths

# %%
must = paper_lengths.set_index(["map", "n"])["shorter than optimum: must collide"]
assert must["circles", 100] and must["circles", 1000]  # both circle paths, including the "free" one
assert not must["squares", 100] and not must["squares", 1000]  # the squares' lengths prove nothing
assert round(optimum["circles"].length_m, 6) == 0.892486 and PAPER_TABLES.loc[0, "paper_length_m"] == 0.88845
print(f"the 100-point circle path (paper: collision-free) is "
      f"{(optimum['circles'].length_m - PAPER_TABLES.loc[0, 'paper_length_m']) * 1e3:.3f} mm shorter than the optimum")

# %% [markdown]
# ## 7. Where collisions come from: the edge check, not the number of points
#
# `scara.replication.experiments.collision_rates` over 30 seeds (0 to 29) per case,
# k = 10, for n = 100 and 1000 and three local planners: `exact` (closed-form
# segment tests), `discrete 5 cm` (points 5 cm apart along each edge) and
# `nodes-only` (only the nodes are checked). A returned path counts as
# colliding if a point of it, sampled every 0.1 mm, lies deeper than 1e-9 m
# inside an obstacle or out of reach.

# %%
RATE_SEEDS_HERE = range(30)
rates = collision_rates(list(MAPS.values()), n_values=(100, 1000), seeds=RATE_SEEDS_HERE, progress=False)
rates["colliding_%"] = rates["colliding_%"].round(2)
rates["median_depth_mm"] = rates["median_depth_mm"].round(3)
print("wrote", save_table(rates, "discussion_collision_rates"))
rates

# %%
assert (rates.loc[rates["edge_check"] == "exact", "colliding"] == 0).all()  # exact never collides, at any n
assert (rates.loc[rates["edge_check"] == "nodes-only", "colliding"] > 0).all()  # nodes-only always can
worst = rates.loc[rates["colliding_%"].idxmax()]
print(f"exact checks: 0 colliding paths in {int(rates.loc[rates['edge_check'] == 'exact', 'found'].sum())} found; "
      f"worst: {worst['map']}, n = {worst['n']}, {worst['edge_check']}: {worst['colliding']} of {worst['found']}")

# %% [markdown]
# The same runs again, keeping every path (these are the same seeds, so the
# same paths): the lengths of the colliding ones, and the shortest of each
# case, against the paper's.

# %%
runs = []
checks = (("exact", None), ("discrete", COARSE_STEP_M), ("nodes-only", None))
for name, sc in MAPS.items():
    for n in (100, 1000):
        for mode, step in checks:
            for seed in RATE_SEEDS_HERE:
                r = scara.plan(sc, n, seed=seed, edge_check=mode, step_m=step if step else 0.01)
                runs.append({"map": name, "n": n, "edge_check": mode if step is None else f"{mode} {step * 100:g} cm",
                             "seed": seed, "found": r.found, "length_m": r.length_m, "path": r.path,
                             "collides": r.found and collides(sc, r.path)})
runs = pd.DataFrame(runs)
found = runs[runs["found"]]
lengths = found.groupby(["map", "n", "edge_check"], sort=False).agg(
    found=("found", "size"), colliding=("collides", "sum"), shortest_m=("length_m", "min"),
    mean_m=("length_m", "mean")).reset_index()
lengths["shortest colliding [m]"] = [
    round(float(g.loc[g["collides"], "length_m"].min()), 5) if g["collides"].any() else np.nan
    for _, g in found.groupby(["map", "n", "edge_check"], sort=False)]
lengths["optimum [m]"] = [round(optimum[m].length_m, 5) for m in lengths["map"]]
lengths = lengths.round({"shortest_m": 5, "mean_m": 5})
assert (lengths["colliding"].to_numpy() == rates["colliding"].to_numpy()).all()  # the same runs as above
print("wrote", save_table(lengths, "discussion_prm_lengths"))
lengths

# %%
circ_colliding = found[(found["map"] == "circles") & found["collides"]]
shortest_colliding_circles = float(circ_colliding["length_m"].min())
print(f"circles, k = 10: shortest colliding path {shortest_colliding_circles:.5f} m, shortest of all "
      f"{found.loc[found['map'] == 'circles', 'length_m'].min():.5f} m; the paper's 1000-point path: "
      f"{PAPER_TABLES.loc[1, 'paper_length_m']} m, its 100-point path: {PAPER_TABLES.loc[0, 'paper_length_m']} m")
assert shortest_colliding_circles > optimum["circles"].length_m > PAPER_TABLES.loc[1, "paper_length_m"]
assert found.loc[found["map"] == "circles", "length_m"].min() > PAPER_TABLES.loc[0, "paper_length_m"]

# %% [markdown]
# No k = 10 run comes near the paper's circle lengths, even with nodes-only
# checks: a colliding k-nearest path only cuts a little into an obstacle
# between two close nodes, and still goes around the union of the circles.
# To be as far below the optimum as the paper's 1000-point path is, a path
# must jump *across* the obstacle, which needs long edges. So
# here is k raised to 50 and 300 (n = 1000, circles, seeds 0 to 9): with
# long edges and no edge check the paths drop well below the optimum; with
# exact checks they approach it from above and never cross it.

# %%
long_rows = []
for k in (10, 50, 300):
    for mode, step in checks:
        res = [scara.plan(circles, 1000, k, seed=seed, edge_check=mode, step_m=step if step else 0.01)
               for seed in range(10)]
        ls = np.array([r.length_m for r in res])
        long_rows.append({"k": k, "edge_check": mode if step is None else f"{mode} {step * 100:g} cm", "runs": len(res),
                          "colliding": int(sum(collides(circles, r.path) for r in res)),
                          "shortest [m]": round(float(ls.min()), 5), "median [m]": round(float(np.median(ls)), 5),
                          "deepest penetration [mm]": round(1e3 * max(path_penetration_m(circles, r.path) for r in res), 3)})
long_edges = pd.DataFrame(long_rows)
print("wrote", save_table(long_edges, "discussion_long_edges"))
long_edges

# %%
le = long_edges.set_index(["k", "edge_check"])
assert (long_edges.loc[long_edges["edge_check"] == "exact", "shortest [m]"] > optimum["circles"].length_m).all()
assert le.loc[(300, "nodes-only"), "shortest [m]"] < PAPER_TABLES.loc[1, "paper_length_m"]
assert le.loc[(10, "nodes-only"), "shortest [m]"] > optimum["circles"].length_m
print(f"k = 300, nodes-only: shortest {le.loc[(300, 'nodes-only'), 'shortest [m]']} m, "
      f"median {le.loc[(300, 'nodes-only'), 'median [m]']} m; the paper: {PAPER_TABLES.loc[1, 'paper_length_m']} m")
thin_opt = {}
for radius in (0.1, 0.1001):
    thin = dataclasses.replace(circles, obstacles=tuple(scara.Circle(c.center, radius) for c in circles.obstacles))
    thin_opt[radius] = scara.shortest_path(thin).length_m
print(f"if the 0.2 m were the circles' diameter: radius 0.1 m, the circles touch at (0.4, 0.4) and the optimum is "
      f"the straight line, {thin_opt[0.1]:.5f} m; radius 0.1001 m closes that point: optimum {thin_opt[0.1001]:.5f} m")
assert thin_opt[0.1001] < PAPER_TABLES.loc[1, "paper_length_m"] < PAPER_TABLES.loc[0, "paper_length_m"]

# %% [markdown]
# **What this suggests (an inference, not a fact: the paper shows neither its
# code nor its figures).** The paper's circle lengths (both below the exact
# optimum) cannot come from a k-nearest PRM with k = 10 on the published
# obstacles, whatever the edge check: ours never gets below the optimum.
# They fit a connection rule with long edges whose collision test misses
# part of the obstacles. MATLAB's `mobileRobotPRM`, the obvious tool in "M-code",
# connects every pair of nodes within `ConnectionDistance` (default: inf)
# whose straight line is free *in the occupancy grid it is given*; a coarse
# grid, or a grid of obstacles drawn smaller than the published ones, would
# give exactly such paths. The "points too close to the obstacles"
# explanation of the paper does not: with exact edge checks, more points
# never produce a collision (table above). One more reading fits both circle
# lengths: circles of radius just over 0.1 m (0.2 m read as a diameter, the
# touching point closed, as a grid would) have an optimum (printed above)
# just below both of the paper's circle lengths. We cannot decide
# between these without the authors' code.

# %%
fig, axes = plt.subplots(1, 2, figsize=(11, 5.5))
for ax, name in zip(axes, MAPS):
    sc = MAPS[name]
    draw_scenario(ax, sc, title=f"{name}, n = 1000, k = 10: exact against nodes-only")
    case = found[(found["map"] == name) & (found["n"] == 1000)]
    hit = case[(case["edge_check"] == "nodes-only") & case["collides"]].sort_values("length_m").iloc[0]
    ok = case[(case["edge_check"] == "exact") & (case["seed"] == hit["seed"])].iloc[0]
    draw_path(ax, ok["path"], color="tab:green", label=f"exact, seed {ok['seed']}: {ok['length_m']:.4f} m")
    draw_path(ax, hit["path"], color="tab:red", label=f"nodes-only, seed {hit['seed']}: {hit['length_m']:.4f} m "
              f"(collides)")
    draw_path(ax, optimum[name].points(), color="tab:purple", linewidth=1.2, linestyle="--",
              label=f"exact optimum {optimum[name].length_m:.4f} m")
    ax.set_xlim(-0.05, 0.85)
    ax.set_ylim(-0.05, 0.85)
    ax.legend(loc="upper right", fontsize=7)
fig.tight_layout()
print("wrote", save_figure(fig, "discussion_collisions.png"))
plt.show()

# %% [markdown]
# ## 8. The narrow passage of the squares map
#
# Squares 1 and 3 overlap in y and leave a vertical gap between them, whose
# width and extent follow from their bounding boxes. The exact
# shortest path runs through it. A PRM path uses the gap if it crosses the
# line y = 0.55 m with x inside the gap (the squares block that line
# elsewhere near the gap). Exact edge checks, the 30 seeds of point 7.

# %%
sq1, sq2, sq3 = squares.obstacles
gap_x = (sq1.bbox[1], sq3.bbox[0])
gap_y = (max(sq1.bbox[2], sq3.bbox[2]), min(sq1.bbox[3], sq3.bbox[3]))
gap_mm = (gap_x[1] - gap_x[0]) * 1e3
waypoints = optimum["squares"].waypoints()
print(f"gap: x from {gap_x[0]:.6g} to {gap_x[1]:.6g} m ({gap_mm:.3f} mm wide), y from {gap_y[0]:.4g} to {gap_y[1]:.4g} m")
print("exact shortest path waypoints [m]:\n", np.round(waypoints, 6))
assert round(gap_mm, 3) == 17.845
assert np.allclose(waypoints[1], (gap_x[0], sq1.bbox[3])) and np.allclose(waypoints[2], (gap_x[1], sq3.bbox[2]))

# %%
gap_rows = []
exact_sq = found[(found["map"] == "squares") & (found["edge_check"] == "exact")]
for n in (100, 1000):
    case = exact_sq[exact_sq["n"] == n]
    uses = []
    for p in case["path"]:
        a, b = p[:-1], p[1:]
        crosses = ((a[:, 1] - 0.55) * (b[:, 1] - 0.55) <= 0) & (a[:, 1] != b[:, 1])
        x_at = a[:, 0] + (0.55 - a[:, 1]) / np.where(crosses, b[:, 1] - a[:, 1], 1.0) * (b[:, 0] - a[:, 0])
        uses.append(bool(np.any(crosses & (x_at >= gap_x[0]) & (x_at <= gap_x[1]))))
    uses = np.array(uses)
    gap_rows.append({"n": n, "runs": len(RATE_SEEDS_HERE), "found": len(case), "through the gap": int(uses.sum()),
                     "through the gap [%]": round(100 * uses.mean(), 2),
                     "mean length through the gap [m]": round(float(case["length_m"][uses].mean()), 5),
                     "mean length around [m]": round(float(case["length_m"][~uses].mean()), 5)})
gap_usage = pd.DataFrame(gap_rows)
print("wrote", save_table(gap_usage, "discussion_gap_usage"))
gap_usage

# %%
assert gap_usage.loc[1, "through the gap [%]"] > gap_usage.loc[0, "through the gap [%]"]
assert (gap_usage["mean length through the gap [m]"] < gap_usage["mean length around [m]"]).all()

# %%
fig, axes = plt.subplots(1, 2, figsize=(11, 5.5))
draw_scenario(axes[0], squares, reach=False, title="squares: PRM paths, n = 1000, exact checks")
for p in exact_sq.loc[exact_sq["n"] == 1000, "path"]:
    axes[0].plot(p[:, 0], p[:, 1], color="tab:orange", alpha=0.35, linewidth=0.8)
axes[0].plot(*waypoints.T, "--", color="tab:purple", linewidth=1.5, zorder=4, label="exact optimum")
axes[0].legend(loc="upper right", fontsize=7)
draw_scenario(axes[1], squares, reach=False, title=f"the gap: {gap_mm:.3f} mm")
for p in exact_sq.loc[exact_sq["n"] == 1000, "path"]:
    axes[1].plot(p[:, 0], p[:, 1], color="tab:orange", alpha=0.35, linewidth=0.8)
axes[1].plot(*waypoints.T, "--", color="tab:purple", linewidth=1.5, zorder=4, label="exact optimum")
axes[1].set_xlim(gap_x[0] - 0.04, gap_x[1] + 0.04)
axes[1].set_ylim(gap_y[0] - 0.02, gap_y[1] + 0.02)
axes[1].set_aspect("auto")
fig.tight_layout()
print("wrote", save_figure(fig, "discussion_gap.png"))
plt.show()

# %% [markdown]
# ## 9. What the paper leaves open, and where each choice is set
#
# Values read from the code, not typed in.

# %%
prm_defaults = {f.name: f.default for f in dataclasses.fields(scara.PRMSettings) if f.name != "n"}
timing = inspect.signature(scara.trajectory.time_path).parameters
choices = pd.DataFrame([
    ("base position", f"circles {circles.arm.base_xy_m}, squares {squares.arm.base_xy_m} m",
     "data/scenarios/*.toml [base] position and reason"),
    ("elbow branch", f"{prm_defaults['elbow']!r}: q2 >= 0, the arccos branch of eq. (2)",
     "scara.model.arm.inverse_kinematics, PRMSettings.elbow, time_path(elbow=)"),
    ("joint limits", "none; reported, not enforced", "scara.trajectory.check_limits"),
    ("timing of the path", f"rest at every corner, quintic edges, v <= {timing['v_max_mps'].default} m/s, "
     f"a <= {timing['a_max_mps2'].default} m/s^2 at the hand", "scara.trajectory (module docstring), time_path"),
    ("masses", "point masses: m1 at the elbow, m2 at the hand, massless links", "scara.model.arm.Arm, scara.dynamics"),
    ("gravity", "'vertical' (as published) by default; 'horizontal' beside it", "scara.dynamics, time_path(gravity=)"),
    ("metric", f"{prm_defaults['metric']!r}: eq. (8); eqs. (9)-(11) available", "scara.metrics, PRMSettings.metric"),
    ("neighbours k", f"{prm_defaults['k']}", "scara.planning.prm.DEFAULT_K"),
    ("edge check", f"{prm_defaults['edge_check']!r} (closed form)", "scara.space, PRMSettings.edge_check"),
    ("sampler", f"{prm_defaults['sampler']!r}", "scara.sampling, PRMSettings.sampler"),
    ("path length in our tables", f"mean over {len(TABLE_SEEDS)} seeds, and the figure run (seed {FIGURE_SEED})",
     "scara.replication.experiments.TABLE_SEEDS, FIGURE_SEED, summarize_timings"),
    ("sampling bounds", f"x {(circles.bounds.xmin, circles.bounds.xmax)}, y {(circles.bounds.ymin, circles.bounds.ymax)} m",
     "data/scenarios/*.toml [bounds]"),
], columns=["open choice", "our choice", "where it is set"])
assert circles.bounds == squares.bounds
print("wrote", save_table(choices, "discussion_open_choices"))
choices

# %% [markdown]
# ## Summary

# %%
pc = PAPER_PRINTED_COEFFICIENTS
summary = pd.DataFrame([
    ("1 reach", "start/goal reachable; base not given",
     f"from the origin the circles' start is {reach.loc[0, 'r from origin [m]']} m away, the squares' start and goal "
     f"{reach.loc[2, 'r from origin [m]']} and {reach.loc[3, 'r from origin [m]']} m (reach 0.65 m); eq. (2)'s arccos "
     f"argument {reach.loc[0, 'eq. (2) arccos argument']}; {(placements['verdict'] != 'ok').sum()} of "
     f"{len(placements)} obvious bases fail; ours: {circles.arm.base_xy_m}, {squares.arm.base_xy_m}"),
    ("2 eq. (1)", "arctan[(Py k1 - Px k2) / (Px k1 - Py k2)]",
     f"t = (0.7, 0.9): printed {printed_q1:.2f} rad, true {ours_q1:.2f}; printed right in "
     f"{eq1_stats.loc[0, 'correct (< 1e-9 rad) %']} % of {N_CONFIGS} configurations, median error "
     f"{eq1_stats.loc[0, 'median error [rad]']} rad"),
    ("3 eq. (6)", f"S2 q1'q2': {pc['tau1_S2_q1d_q2d']}, S2 q2'^2: {pc['tau1_S2_q2d2']}",
     f"{ours['tau1_S2_q1d_q2d']:.5g} and {ours['tau1_S2_q2d2']:.6g} (sympy); the other 11 are truncated; "
     f"torque error along the figure runs at most "
     f"{printed_err['max error [% of peak]'].max()} % of the peak"),
    ("4 gravity", "in the plane of motion",
     f"without gravity (a real SCARA) the RMS torque is {gravity_table['horizontal / vertical, RMS [%]'].min()} to "
     f"{gravity_table['horizontal / vertical, RMS [%]'].max()} % of the published; circles, joint 2: "
     f"{gravity_table.loc[1, 'RMS horizontal [N m]']} N m RMS instead of {gravity_table.loc[1, 'RMS vertical [N m]']}"),
    ("5 circles", "two obstacles", f"centres {centre_distance:.3g} m apart < {c1.radius + c2.radius:.3g} m: one "
     f"obstacle from x = {union_x[0]:.3g} to {union_x[1]:.3g} m"),
    ("6 lengths", "circles n = 100: 0.88845 m, collision-free",
     f"exact optimum {optimum['circles'].length_m:.6f} m: the paper's path is shorter, so it collides (so does "
     f"the 1000-point one, {PAPER_TABLES.loc[1, 'paper_length_m']} m); the squares' lengths are "
     f"{paper_lengths.loc[2, 'paper / optimum']} and {paper_lengths.loc[3, 'paper / optimum']} x the optimum"),
    ("7 collisions", "1000 points: too close to the obstacles",
     f"exact checks: 0 colliding of {int(rates.loc[rates['edge_check'] == 'exact', 'found'].sum())}; nodes-only: "
     f"{int(rates.loc[rates['edge_check'] == 'nodes-only', 'colliding'].sum())} of "
     f"{int(rates.loc[rates['edge_check'] == 'nodes-only', 'found'].sum())} (30 seeds); k = 10 never gets below "
     f"{shortest_colliding_circles:.4f} m on the circles; long edges (k = 300, nodes-only) give "
     f"{le.loc[(300, 'nodes-only'), 'shortest [m]']} m (inference: a long-edge rule, e.g. MATLAB's)"),
    ("8 gap", "not mentioned", f"{gap_mm:.3f} mm wide; the optimum goes through it; PRM (exact) uses it in "
     f"{gap_usage.loc[0, 'through the gap [%]']} % (n = 100) and {gap_usage.loc[1, 'through the gap [%]']} % "
     f"(n = 1000) of the runs"),
    ("open choices", "not stated", "see the table above: base, elbow 'down', no joint limits, quintic timing, "
     "point masses, eq. (8) with k = 10, mean of 20 seeds, bounds [0, 0.8]^2"),
], columns=["point", "paper says", "we find"])
print("wrote", save_table(summary, "discussion_summary"))
with pd.option_context("display.max_colwidth", None):
    display(summary)
