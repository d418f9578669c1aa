"""The execution's target (``python -m benchmarks.bench --execution-only``): a 10 s motion simulated at 1 kHz.

A smooth 10 s reference of all four joints (each a sum of two sines within its range, from rest) run through the
``circles_cell`` plant (:func:`scara.execution.simulate.simulate`: the physics, the controller, the judge's
contact check at every step) with the paper robot's torque limits: at most :data:`SIM_TARGET_S` seconds of
wall time (median of the repetitions), and at most :data:`SIM_OVER_PHYSICS_TARGET` times the bare physics,
10 000 ``mj_step`` calls of the same model with a constant control, in the same run.
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

from scara.execution.mjcf import TIMESTEP_S, plant
from scara.execution.simulate import simulate
from scara.model.robot import PAPER_ROBOT
from scara.model.rrpr import GRAVITY_DOWN_MPS2
from scara.world.scenario import load_scenario

SIM_DURATION_S = 10.0
SIM_TARGET_S = 2.0
#: ... and at most this many times the bare physics of the same steps (the controller and the judge's contact check
#: on top of MuJoCo's step).
SIM_OVER_PHYSICS_TARGET = 15.0
SIM_SCENARIO = "circles_cell"


def reference(duration_s: float = SIM_DURATION_S):
    """``(t, q, qd, qdd)`` (N, 4): each joint ``q0 + a (1 - cos(w t)) + b sin(2 w t)^2`` (from rest), sampled every
    physics step."""
    t = np.arange(int(round(duration_s / TIMESTEP_S)) + 1) * TIMESTEP_S
    q0 = np.array([0.3, -0.4, 0.05, 0.0])
    a, b, w = np.array([0.4, 0.5, 0.04, 1.0]), np.array([0.1, 0.2, 0.02, 0.5]), 2 * np.pi / 5.0
    c, s2 = np.cos(w * t)[:, None], np.sin(2 * w * t)[:, None]
    q = q0 + a * (1 - c) + b * s2**2
    qd = a * w * np.sin(w * t)[:, None] + b * 4 * w * s2 * np.cos(2 * w * t)[:, None]
    qdd = a * w**2 * c + b * 8 * w**2 * (np.cos(2 * w * t)[:, None] ** 2 - s2**2)
    return t, q, qd, qdd


def sim_run(reps: int = 5) -> pd.DataFrame:
    """Median wall time [s] of the 10 s simulated motion and of the bare physics floor, interleaved."""
    import mujoco

    model = plant(PAPER_ROBOT, load_scenario(SIM_SCENARIO), gravity_mps2=GRAVITY_DOWN_MPS2)
    ref = reference()
    simulate(model, *ref, torque_max=PAPER_ROBOT.torque_max)  # warm-up, not timed
    sims, floors = [], []
    for _ in range(reps):
        t0 = time.perf_counter()
        run = simulate(model, *ref, torque_max=PAPER_ROBOT.torque_max)
        sims.append(time.perf_counter() - t0)
        d = mujoco.MjData(model.physics)
        d.qpos[:] = ref[1][0]
        t0 = time.perf_counter()
        for _ in range(len(ref[0])):
            mujoco.mj_step(model.physics, d)
        floors.append(time.perf_counter() - t0)
    return pd.DataFrame([{"motion_s": SIM_DURATION_S, "steps": len(ref[0]), "sim_s": float(np.median(sims)),
                          "bare_physics_s": float(np.median(floors)),
                          "sim_over_physics": float(np.median(sims) / np.median(floors)),
                          "max_tip_error_m": run.max_tip_error_m, "contact": run.in_contact}])


def check_sim_targets(table: pd.DataFrame) -> pd.DataFrame:
    row = table.iloc[0]
    return pd.DataFrame([{"target": "10 s simulated at 1 kHz [s]", "measured": row["sim_s"],
                          "limit": f"<= {SIM_TARGET_S:g}", "met": bool(row["sim_s"] <= SIM_TARGET_S)},
                         {"target": "simulation / bare physics", "measured": row["sim_over_physics"],
                          "limit": f"<= {SIM_OVER_PHYSICS_TARGET:g}",
                          "met": bool(row["sim_over_physics"] <= SIM_OVER_PHYSICS_TARGET)}])
