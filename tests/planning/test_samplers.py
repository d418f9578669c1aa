"""The Gaussian and bridge samplers (scara.planning.samplers), in the hand space and the joint space.

References used here, independent of the code under test:

* the one-pair-at-a-time loops of the papers (Boor, Overmars and van der
  Stappen, ICRA 1999; Hsu, Jiang, Reif and Sun, ICRA 2003), written out in
  plain Python over the same two spawned streams: the batched samplers must
  give the same bits, whatever the batch size;
* a counting wrapper around the validity checker: every state it sees;
* shapely for the geometry: the hand's free region (box, reach annulus, minus
  the obstacles) and its boundary, and the arm's links as line strings.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import shapely

import scara.planning.samplers as samplers
from scara.geometry.links import link_points
from scara.planning.hand.space import CartesianSpace
from scara.planning.joint.space import JointSpace, wrap
from scara.planning.prm import PRMSettings, plan
from scara.planning.samplers import SAMPLERS, NoFreeSpaceError, make_sampler, sample_free
from scara.world.scenario import load_scenario
from shapely_oracle import shapely_bracket

CIRCLES, SQUARES, NARROW = (load_scenario(name) for name in ("circles", "squares", "narrow"))
PAIR_SAMPLERS = ("gaussian", "bridge")


def joint_space(name: str = "circles", limits_rad=None) -> JointSpace:
    """The joint space of the map ``name``, the arm at its whole-arm base (where whole-arm problems stand it)."""
    sc = JointSpace.placed(load_scenario(name))
    if limits_rad is not None:
        sc = dataclasses.replace(sc, joint_limits_rad=limits_rad)
    return JointSpace(sc)


#: The spaces every sampler must work in: the hand, the joint torus, and a joint box (limits).
SPACES = {
    "hand-circles": lambda: CartesianSpace(CIRCLES),
    "hand-squares": lambda: CartesianSpace(SQUARES),
    "joint-torus": lambda: joint_space("circles"),
    "joint-box": lambda: joint_space("squares", ((-2.6, 2.9), (-2.4, 2.5))),
}


class Counting:
    """A validity checker that counts every state passed to ``valid``."""

    def __init__(self, inner):
        self.inner, self.states, self.calls = inner, 0, 0

    def valid(self, states):
        states = np.asarray(states, dtype=float)
        self.states += len(states)
        self.calls += 1
        return self.inner.valid(states)

    def blocked_by(self, states):
        return self.inner.blocked_by(states)

    def why_invalid(self, state):
        return self.inner.why_invalid(state)


# ---- the papers' loops, one pair at a time ------------------------------------------------------------


def reference(name: str, space, seed: int, n: int) -> tuple[np.ndarray, np.ndarray, int, int]:
    """The sampler ``name`` as a plain loop: (kept states, the pair each came from (0-based), pairs used, validity
    checks up to the n-th kept)."""
    uniform, normal = np.random.default_rng(seed).spawn(2)
    lower, upper = np.asarray(space.lower, dtype=float), np.asarray(space.upper, dtype=float)
    sigma = 0.1 * math.dist(lower.tolist(), upper.tolist())  # 0.1 x the box's diagonal (math.dist: the same float)
    periodic = isinstance(space, JointSpace) and space.periodic
    validity = space.validity()

    def ok(q):
        return bool(validity.valid(q[None])[0])

    def near(q):
        q2 = q + sigma * normal.standard_normal(2)
        return wrap(q2) if periodic else q2  # beyond a box: left for the checker to refuse

    kept, index, pairs, checks = [], [], 0, 0
    while len(kept) < n:
        q1 = lower + (upper - lower) * uniform.random(2)
        pairs += 1
        if name == "gaussian":
            q2 = near(q1)
            v1, v2 = ok(q1), ok(q2)
            checks += 2
            if v1 != v2:
                kept.append(q1 if v1 else q2)
                index.append(pairs - 1)
        else:
            checks += 1
            if ok(q1):
                continue
            q2 = near(q1)
            checks += 1
            if ok(q2):
                continue
            mid = space.interpolate(q1[None], q2[None], np.array([0.5]))[0]
            checks += 1
            if ok(mid):
                kept.append(mid)
                index.append(pairs - 1)
    return np.array(kept), np.array(index), pairs, checks


@pytest.mark.parametrize("batch", [None, 7, 1])
@pytest.mark.parametrize("space_name", ["hand-squares", "joint-torus", "joint-box"])
@pytest.mark.parametrize("name", PAIR_SAMPLERS)
def test_batched_states_are_the_one_at_a_time_loops_bit_for_bit(name, space_name, batch, monkeypatch):
    if batch is not None:
        monkeypatch.setattr(samplers, "MAX_BATCH", batch)
    space = SPACES[space_name]()
    n = 40 if name == "gaussian" else (25 if space.name == "hand" else 6)
    want, want_index, pairs, checks = reference(name, space, 5, n)
    counting = Counting(space.validity())
    sampler = make_sampler(name, space, counting, np.random.default_rng(5))
    got, index = sampler.sample(n)
    assert got.shape == (n, 2) and index[-1] + 1 == pairs
    assert np.array_equal(got, want)  # bit for bit
    assert np.array_equal(index, want_index)  # the draw each state came from
    # The counter is every state the checker saw; one pair per batch stops exactly at the n-th kept state.
    assert sampler.validity_checks == counting.states
    if batch == 1:
        assert sampler.validity_checks == checks
    else:
        assert sampler.validity_checks >= checks
    if name == "gaussian":
        assert sampler.validity_checks % 2 == 0  # two per pair


def test_the_torus_reference_wraps_and_the_box_reference_does_not():
    """The references above see the seam: on the torus some second states are wrapped, in a box none are kept beyond it."""
    torus, box = joint_space("circles"), SPACES["joint-box"]()
    pts, _ = make_sampler("gaussian", torus, torus.validity(), np.random.default_rng(0)).sample(3000)
    assert np.all((pts >= -math.pi) & (pts < math.pi))
    lim = np.array(box.scenario.joint_limits_rad)
    pts, _ = make_sampler("gaussian", box, box.validity(), np.random.default_rng(0)).sample(3000)
    assert np.all((pts >= lim[:, 0]) & (pts <= lim[:, 1]))


def test_sigma_is_a_tenth_of_the_sampling_boxs_diagonal():
    hand, torus = CartesianSpace(CIRCLES), joint_space()
    assert make_sampler("gaussian", hand, hand.validity(), np.random.default_rng(0)).sigma == pytest.approx(
        0.1 * 0.8 * math.sqrt(2), rel=1e-15)  # [m]
    assert make_sampler("bridge", torus, torus.validity(), np.random.default_rng(0)).sigma == pytest.approx(
        0.1 * 2 * math.pi * math.sqrt(2), rel=1e-15)  # [rad]


# ---- every state valid, counters exact ----------------------------------------------------------------


@pytest.mark.parametrize("space_name", list(SPACES))
@pytest.mark.parametrize("name", ["uniform", "halton", *PAIR_SAMPLERS])
def test_every_state_is_valid_and_the_counter_counts_every_check(name, space_name):
    space = SPACES[space_name]()
    n = 2000 if space.name == "hand" or name not in ("bridge",) else 300
    counting = Counting(space.validity())
    sampler = make_sampler(name, space, counting, np.random.default_rng(1))
    pts, index = sampler.sample(n)
    assert pts.shape == (n, 2) and index.shape == (n,) and index[0] >= 0 and np.all(np.diff(index) > 0)
    assert np.all(space.validity().valid(pts))
    assert sampler.validity_checks == counting.states > 0 and sampler.drawn > index[-1]
    again, index_again = make_sampler(name, space, space.validity(), np.random.default_rng(1)).sample(n)
    assert np.array_equal(pts, again) and np.array_equal(index, index_again)  # same seed, same bits
    states, drawn = sample_free(space, n, np.random.default_rng(1), name)
    assert np.array_equal(states, pts) and drawn == index[-1] + 1


@pytest.mark.parametrize("space_name", ["hand-squares", "joint-torus", "joint-box"])
@pytest.mark.parametrize("name", ["uniform", "halton", *PAIR_SAMPLERS])
def test_calls_in_turn_continue_the_stream_as_one_call(name, space_name):
    """sample(n1), sample(n2), ... gives the states and draw indices of one sample(n1 + n2 + ...), whatever the
    batches each call made; the validity checks spent may differ (a call's last batch judges states kept for later)."""
    space = SPACES[space_name]()
    sizes = (30, 1, 17, 52) if name != "bridge" or space.name == "hand" else (3, 1, 4, 2)
    whole, whole_index = make_sampler(name, space, space.validity(), np.random.default_rng(2)).sample(sum(sizes))
    sampler = make_sampler(name, space, space.validity(), np.random.default_rng(2))
    parts = [sampler.sample(m) for m in sizes]
    assert np.array_equal(np.concatenate([p for p, _ in parts]), whole)
    assert np.array_equal(np.concatenate([i for _, i in parts]), whole_index)
    assert [len(p) for p, _ in parts] == list(sizes)
    assert np.all(space.validity().valid(whole))


# ---- what distinguishes each sampler from uniform -----------------------------------------------------


def hand_free_region(sc):
    """The hand's free region as shapely sees it: box, reach annulus, minus the (outer-bracketed) obstacles."""
    b, arm = sc.bounds, sc.arm
    base = shapely.Point(arm.base_xy_m)
    annulus = base.buffer(arm.r_max_m, quad_segs=256).difference(base.buffer(arm.r_min_m, quad_segs=256))
    _, outer = shapely_bracket(sc.obstacles)
    return shapely.box(b.xmin, b.ymin, b.xmax, b.ymax).intersection(annulus).difference(outer)


@pytest.mark.parametrize("sc", [CIRCLES, SQUARES], ids=["circles", "squares"])
def test_gaussian_and_bridge_states_lie_nearer_the_free_spaces_boundary(sc):
    """Median distance to the boundary of the hand's free region: uniform 43 / 30 mm (circles / squares),
    Gaussian 37 / 23 mm, bridge 28 / 16 mm (5000 states, seed 0)."""
    space = CartesianSpace(sc)
    boundary = hand_free_region(sc).boundary
    median = {}
    for name in ("uniform", *PAIR_SAMPLERS):
        pts, _ = make_sampler(name, space, space.validity(), np.random.default_rng(0)).sample(5000)
        median[name] = float(np.median(shapely.distance(shapely.points(pts), boundary)))
    assert median["gaussian"] < 0.92 * median["uniform"]
    assert median["bridge"] < 0.75 * median["uniform"]
    assert median["bridge"] < median["gaussian"]


def test_in_the_joint_space_the_links_pass_nearer_the_obstacles():
    """Median clearance of the arm's links (shapely) on circles: uniform 150 mm, Gaussian 111 mm, bridge 20 mm."""
    space = joint_space("circles")
    _, outer = shapely_bracket(space.scenario.obstacles)
    median = {}
    for name, n in (("uniform", 2000), ("gaussian", 2000), ("bridge", 400)):
        q, _ = make_sampler(name, space, space.validity(), np.random.default_rng(0)).sample(n)
        base, elbow, hand = link_points(q, space.arm)
        links = shapely.linestrings(np.stack([base, elbow, hand], axis=1))
        assert not np.any(shapely.intersects(links, shapely_bracket(space.scenario.obstacles)[0].buffer(-1e-9)))
        median[name] = float(np.median(shapely.distance(links, outer)))
    assert median["gaussian"] < 0.85 * median["uniform"]
    assert median["bridge"] < 0.3 * median["uniform"]


def test_bridge_states_land_in_the_narrow_slit_far_more_often_than_uniform_ones():
    """The slit of the narrow map is 0.018 % of the free area; uniform puts 0.015 % of its states there, the bridge test 0.19 %."""
    space = CartesianSpace(NARROW)
    free = hand_free_region(NARROW)
    slit = shapely.box(0.398, 0.34, 0.402, 0.36).intersection(free)
    area_share = slit.area / free.area
    assert 1e-4 < area_share < 3e-4

    def share(name):
        pts, _ = make_sampler(name, space, space.validity(), np.random.default_rng(0)).sample(20_000)
        return float(np.mean(shapely.covers(slit, shapely.points(pts))))

    uniform, bridge = share("uniform"), share("bridge")
    assert uniform < 3 * area_share
    assert bridge > 5 * max(area_share, uniform)


# ---- giving up -------------------------------------------------------------------------------------------


class Constant:
    def __init__(self, value: bool):
        self.value = value

    def valid(self, states):
        return np.full(len(states), self.value)


@pytest.mark.parametrize("value", [True, False])
@pytest.mark.parametrize("name", PAIR_SAMPLERS)
def test_no_kept_state_in_max_barren_draws_raises(name, value, monkeypatch):
    """All valid: no pair straddles the boundary, no bridge has invalid ends. None valid: nothing to keep."""
    monkeypatch.setattr(samplers, "MAX_BARREN_DRAWS", 5000)
    space = CartesianSpace(CIRCLES)
    sampler = make_sampler(name, space, Constant(value), np.random.default_rng(0))
    with pytest.raises(NoFreeSpaceError, match=rf"no {name} sample in \d+ draws"):
        sampler.sample(10)


# ---- the planner and the command line -------------------------------------------------------------------


@pytest.mark.parametrize("name", PAIR_SAMPLERS)
def test_the_settings_the_planner_and_both_spaces_take_them(name):
    assert PRMSettings(100, sampler=name).sampler == name
    hand = plan(SQUARES, 300, sampler=name, seed=1)
    assert hand.roadmap.settings.sampler == name and hand.n_nodes == 300
    assert np.all(SQUARES.is_free(hand.roadmap.points))
    joint = plan(CIRCLES, 60, sampler=name, seed=1, space="joint")
    assert joint.roadmap.settings.sampler == name and joint.n_nodes == 60
    assert np.all(joint.problem.validity.valid(joint.roadmap.points))
    assert joint.roadmap.validity_checks > 60


def test_the_cli_offers_the_registered_samplers(capsys):
    from scara.cli import main

    assert {"uniform", "halton", "gaussian", "bridge"} <= set(SAMPLERS)
    assert main(["plan", "circles", "--sampler", "sobol"]) == 2
    err = capsys.readouterr().err
    assert "--sampler: invalid choice: 'sobol'" in err
    for name in SAMPLERS:
        assert repr(name) in err  # argparse lists the choices: the registry
    assert main(["plan", "narrow", "--sampler", "bridge", "--n", "300", "--no-optimum", "--json"]) == 0
    assert '"sampler": "bridge"' in capsys.readouterr().out
