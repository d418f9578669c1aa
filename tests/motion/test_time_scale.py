"""The time-optimal timing under a change of time scale, and at extreme limits.

With no gravity torque in the plane (``gravity="horizontal"``), the motion
equations are homogeneous in time: speed limits x c and acceleration and
torque limits x c^2 admit exactly the motions ``q(c t)``, so the optimal
duration must be the duration / c, for every c, with the same limits active
at the same fractions of the motion. Whatever the limits, the returned
timing keeps them (checked on a resampling against the model's inverse
dynamics), or none is returned.
"""

import numpy as np
import pytest

import scara
from scara.motion import InfeasibleLimitsError, Limits, check_limits, share_none_active
from scara.motion.optimal import GRID_LIMIT_TOLERANCE, _check_grid_limits

SCALES = (1e-3, 1e-1, 1.0, 10.0, 1e2, 1e4)
BASE = Limits(qd_max=3.0, qdd_max=20.0, tau_max=(60.0, 20.0))


def _scaled(limits: Limits, c: float) -> Limits:
    return Limits(qd_max=tuple(c * v for v in limits.qd_max), qdd_max=tuple(c * c * v for v in limits.qdd_max),
                  tau_max=tuple(c * c * v for v in limits.tau_max))


@pytest.fixture(scope="module", params=["hand", "joint"])
def plan(request):
    result = scara.plan("circles", 300, seed=0, space=request.param)
    assert result.found
    return result


def _holds(traj, limits, samples=4000, slack=1.01):
    """Every limit within 1 % on a resampling of at least ``samples`` points and 20 per edge (the model's torques)."""
    table = traj.table(max(samples / traj.duration_s, 20 / np.min(np.diff(traj.times_s))))
    loose = [tuple(slack * v for v in getattr(limits, f)) if getattr(limits, f) else None
             for f in ("qd_max", "qdd_max", "tau_max")]
    return check_limits(table, *loose), table


def test_duration_scales_as_one_over_c(plan):
    reference = plan.trajectory(gravity="horizontal", timing="optimal", limits=BASE)
    _, ref_table = _holds(reference, BASE)
    ref_share = share_none_active(ref_table, BASE)
    for c in SCALES:
        limits = _scaled(BASE, c)
        traj = plan.trajectory(gravity="horizontal", timing="optimal", limits=limits)
        assert traj.duration_s * c == pytest.approx(reference.duration_s, rel=1e-9), c
        np.testing.assert_allclose(traj.times_s * c, reference.times_s, rtol=1e-9, atol=1e-12 * reference.duration_s)
        violations, table = _holds(traj, limits)
        assert violations == [], (c, violations)
        # The same motion in scaled time: the same share of it with no limit active.
        assert share_none_active(table, limits) == pytest.approx(ref_share, abs=1e-6), c
        assert share_none_active(table, limits) < 0.05, c


@pytest.mark.parametrize("limits", [
    Limits(qd_max=3.0, qdd_max=1e-9, tau_max=(60.0, 20.0)),
    Limits(qd_max=1e-9, qdd_max=20.0),
    Limits(qd_max=1e9, qdd_max=1e9, tau_max=(1e9, 1e-6)),
    Limits(qdd_max=(1e-6, 1e6)),
])
def test_extreme_limits_are_kept_or_refused(limits):
    result = scara.plan("circles", 300, seed=0)
    try:
        traj = result.trajectory(gravity="horizontal", timing="optimal", limits=limits)
    except InfeasibleLimitsError as exc:
        assert "limit" in str(exc)
        return
    violations, _ = _holds(traj, limits)
    assert violations == []
    # Independent lower bound: no joint can cover its travel on an edge faster than its speed limit allows.
    if limits.qd_max is not None:
        q = traj.joints(traj.times_s)[0]
        least = np.max(np.abs(np.diff(q, axis=0)) / np.array(limits.qd_max), axis=1)
        assert np.all(np.diff(traj.times_s) >= least * (1 - 1e-9))


def test_a_solution_over_its_limits_is_refused():
    """The grid check that guards the solver's output: speeds 1 % over the limit at one grid point are refused."""
    u = np.linspace(0.0, 1.0, 5)
    q_u = np.ones((5, 2))
    limits = Limits(qd_max=1.0)
    ud = np.array([0.0, 0.5, 1.01, 0.5, 0.0])
    udd = (ud[1:] ** 2 - ud[:-1] ** 2) / (2 * np.diff(u))
    with pytest.raises(InfeasibleLimitsError, match="qd_max for joint 1"):
        _check_grid_limits(ud, udd, q_u, np.zeros((5, 2)), None, limits, 1.0, 0, 1, u, 1.0)
    ok = np.array([0.0, 0.5, 1.0 + GRID_LIMIT_TOLERANCE / 2, 0.5, 0.0])
    udd = (ok[1:] ** 2 - ok[:-1] ** 2) / (2 * np.diff(u))
    _check_grid_limits(ok, udd, q_u, np.zeros((5, 2)), None, limits, 1.0, 0, 1, u, 1.0)
