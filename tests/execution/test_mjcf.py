"""The MuJoCo model of the four-axis robot and its cell (scara.execution.mjcf) against our closed-form dynamics
(scara.model.rrpr), the parts of scara.planning.cell.body, and the exact separations of the cell's validity test."""

import dataclasses

import mujoco
import numpy as np
import pytest
import shapely
from shapely.ops import unary_union

from scara.execution import mjcf
from scara.geometry.links import link_points
from scara.geometry.obstacles import Polygon
from scara.model import rrpr
from scara.model.robot import PAPER_ROBOT
from scara.model.robot_files import bundled_robots, load_robot
from scara.planning.cell.body import cell_bodies
from scara.planning.cell.validity import CellValidity
from scara.world.scenario import load_scenario
from tests.cell_helpers import ROBOT, random_cell
from tests.model.test_rrpr_dynamics import SPREAD, random_states

ROBOTS = [PAPER_ROBOT, SPREAD] + [load_robot(name) for name in bundled_robots() if name != "paper"]
IDS = ["paper-robot", "spread"] + [name for name in bundled_robots() if name != "paper"]


def gravity(robot, which):
    return rrpr.GRAVITY_DOWN_MPS2 if which == "down" else rrpr.paper_gravity_mps2(robot)


@pytest.mark.parametrize("robot", ROBOTS, ids=IDS)
@pytest.mark.parametrize("payload_kg", [0.0, 2.5])
@pytest.mark.parametrize("which", ["down", "paper"])
def test_mj_inverse_matches_rrpr(robot, payload_kg, which):
    """MuJoCo's inverse dynamics on the generated model is ours, to 1e-6 N m / N, constraints (limits, contacts)
    disabled; the paper robot's point masses carry MuJoCo's tiny inertias, whose effect is inside that."""
    g = gravity(robot, which)
    m = mjcf.model(robot, gravity_mps2=g, payload_kg=payload_kg)
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    d = mujoco.MjData(m)
    q, qd, qdd = random_states(robot, 300, seed=7)
    ours = rrpr.inverse_dynamics(robot, q, qd, qdd, gravity_mps2=g, payload_kg=payload_kg)
    ref = np.empty_like(ours)
    for i in range(len(q)):
        d.qpos[:], d.qvel[:], d.qacc[:] = q[i], qd[i], qdd[i]
        mujoco.mj_inverse(m, d)
        ref[i] = d.qfrc_inverse
    assert np.max(np.abs(ours - ref)) <= 1e-6
    assert np.max(np.abs(ref)) > 1.0  # the check has teeth
    # the tiny inertias' bound: 4 (J1 feels every body) times the largest acceleration, far below the tolerance
    assert 4 * mjcf.TINY_INERTIA_KGM2 * np.max(np.abs(qdd)) < 1e-6 / 100


def test_point_masses_get_the_tiny_inertia():
    m = mjcf.model(PAPER_ROBOT, gravity_mps2=rrpr.GRAVITY_DOWN_MPS2)
    for name in ("link1", "link2", "shaft"):
        inertia = m.body_inertia[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)]
        np.testing.assert_array_equal(inertia, mjcf.TINY_INERTIA_KGM2)


@pytest.mark.parametrize("robot", ROBOTS, ids=IDS)
def test_masses_and_mass_matrix(robot):
    payload = 1.5
    m = mjcf.model(robot, gravity_mps2=rrpr.GRAVITY_DOWN_MPS2, payload_kg=payload)
    total = robot.link1.mass_kg + robot.link2.mass_kg + robot.shaft_mass_kg + robot.tool.mass_kg + payload
    assert float(np.sum(m.body_mass)) == pytest.approx(total, rel=1e-14)
    d = mujoco.MjData(m)
    q, _, _ = random_states(robot, 50, seed=4)
    ours = rrpr.mass_matrix(robot, q, payload)
    full = np.empty((4, 4))
    for i in range(len(q)):
        d.qpos[:] = q[i]
        mujoco.mj_forward(m, d)
        mujoco.mj_fullM(m, d, full)
        np.testing.assert_allclose(full, ours[i], rtol=0, atol=1e-9)


@pytest.mark.parametrize("robot", ROBOTS, ids=IDS)
def test_tip_site_and_part_geoms_are_the_planners_bodies(robot):
    """MuJoCo's tip site is rrpr's tip; each part's geoms stand where scara.planning.cell.body puts the part."""
    sc = random_cell(1)
    base = sc.arm.base_xy_m
    pl = mjcf.plant(robot, dataclasses.replace(sc, arm=robot.arm.at(base)), gravity_mps2=rrpr.GRAVITY_DOWN_MPS2)
    m, d = pl.model, mujoco.MjData(pl.model)
    q, _, _ = random_states(robot, 40, seed=9)
    bodies = cell_bodies(robot, base, q[:, :3])
    tip = rrpr.tip_pose(robot, q, base)
    gid = {name: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, name)
           for name in ("link1_root", "link1_end", "link2_root", "link2_end", "shaft", "tool", "link1_box")}
    for i in range(len(q)):
        d.qpos[:] = q[i]
        mujoco.mj_forward(m, d)
        np.testing.assert_allclose(d.site_xpos[0], tip[i, :3], atol=1e-12)
        for name, p, end in (("link1_root", 0, "a"), ("link1_end", 0, "b"), ("link2_root", 1, "a"),
                             ("link2_end", 1, "b"), ("shaft", 2, "a"), ("tool", 3, "a")):
            g = gid[name]
            np.testing.assert_allclose(d.geom_xpos[g, :2], getattr(bodies, end)[p, i], atol=1e-12)
            assert m.geom_size[g, 0] == bodies.radius_m[p]
            z = d.geom_xpos[g, 2] + np.array([-1, 1]) * m.geom_size[g, 1]
            np.testing.assert_allclose(z, [bodies.z_lo_m[p, i], bodies.z_hi_m[p, i]], atol=1e-12)
        # the box spans the link: its half length along the link, its half width the radius
        g = gid["link1_box"]
        np.testing.assert_allclose(d.geom_xpos[g, :2], 0.5 * (bodies.a[0, i] + bodies.b[0, i]), atol=1e-12)
        assert m.geom_size[g, 1] == bodies.radius_m[0]


def exact_depth(validity, q):
    """(N,) the deepest penetration [m] of any moving part into any obstacle, exact where every part's segment stays
    out of every footprint (the capsule's depth is then its radius less the segment's distance), and that mask: a
    product of convex sets (a convex piece times a height interval) is left along the shallower factor."""
    d_xy, gap = validity.separation(q[:, :3])
    radius = validity.radii_m[None, :, None]
    depth = np.where((d_xy < 0) & (gap < 0), np.minimum(-d_xy, -gap), 0.0).max(axis=(1, 2))
    exact = ((d_xy > -radius + 1e-4) | (gap >= 0)).all(axis=(1, 2))
    return depth, exact


def mujoco_depth(plant, q):
    """(N,) MuJoCo's deepest contact [m] (0: none) at the states, and whether every contact is arm-obstacle."""
    m, d = plant.model, mujoco.MjData(plant.model)
    out, pairs_ok = np.zeros(len(q)), True
    for i in range(len(q)):
        d.qpos[:] = q[i]
        mujoco.mj_forward(m, d)
        if d.ncon:
            out[i] = max(0.0, -float(np.min(d.contact.dist)))
            g = d.contact.geom
            pairs_ok &= bool(np.all((plant.geom_part[g].max(axis=1) >= 0) & (plant.geom_obstacle[g].max(axis=1) >= 0)))
    return out, pairs_ok


def validity_of(sc):
    lo, hi = np.array(ROBOT.limits[:3]).T
    return CellValidity(sc, ROBOT, lo, hi)


@pytest.mark.parametrize("seed", [0, 1])
def test_contact_depths_are_the_exact_penetrations(seed):
    """Random cells (circles, rotated rectangles, random heights): at random states MuJoCo finds a contact exactly
    where a part meets an obstacle, as deep as the exact separation says (to 1e-5 m); clear states give none."""
    sc = random_cell(seed)
    plant = mjcf.plant(ROBOT, sc, gravity_mps2=rrpr.GRAVITY_DOWN_MPS2)
    q, _, _ = random_states(ROBOT, 2000, seed=seed)
    depth, exact = exact_depth(validity_of(sc), q)
    ours, pairs_ok = mujoco_depth(plant, q)
    assert pairs_ok
    assert np.count_nonzero(exact & (depth > 1e-3)) > 50 and np.count_nonzero(depth == 0) > 500
    np.testing.assert_allclose(ours[exact], depth[exact], rtol=0, atol=1e-5)
    clear = validity_of(sc).clearance(q[:, :3]) > 1e-6
    assert np.all(ours[clear] == 0.0)


def test_polygon_pieces_are_placed_exactly():
    """A non-convex polygon becomes its convex pieces (their union is the polygon, by shapely); each piece, as an
    obstacle of its own, is what MuJoCo collides with, as deep as the exact separation from that piece. MuJoCo's depth
    is that of the deepest pair of convex pieces (a link is a box and two cylinders): never deeper than the exact
    penetration of the union, and equal to it but where the union's shortest way out differs from every piece's."""
    poly = Polygon(((0.3, -0.3), (0.6, -0.3), (0.6, 0.05), (0.45, -0.15), (0.3, 0.05)))
    pieces = poly.convex_parts.polygons
    union = unary_union([shapely.Polygon(p) for p in pieces])
    assert len(pieces) == 3 and union.symmetric_difference(poly.to_shapely()).area <= 1e-15
    sc = random_cell(3, count=(2, 3))
    one = dataclasses.replace(sc, obstacles=sc.obstacles + (poly,), obstacle_z_m=sc.obstacle_z_m + ((0.0, 0.42),))
    split = dataclasses.replace(sc, obstacles=sc.obstacles + tuple(Polygon(tuple(map(tuple, p))) for p in pieces),
                                obstacle_z_m=sc.obstacle_z_m + ((0.0, 0.42),) * len(pieces))
    plant = mjcf.plant(ROBOT, one, gravity_mps2=rrpr.GRAVITY_DOWN_MPS2)
    assert np.count_nonzero(plant.geom_obstacle == len(sc.obstacles)) == 3
    q, _, _ = random_states(ROBOT, 2000, seed=5)
    depth, exact = exact_depth(validity_of(split), q)
    ours, _ = mujoco_depth(plant, q)
    assert np.count_nonzero(exact & (depth > 1e-3)) > 50
    assert np.all(ours[exact] <= depth[exact] + 1e-6)
    close = np.abs(ours - depth)[exact] <= 1e-5
    assert np.mean(close) >= 0.99
    np.testing.assert_allclose(ours[exact], depth[exact], rtol=0.01, atol=1e-5)


def test_plane_map_links_in_one_slab():
    """A plane map (squares: rectangles): the links are capsules of the scenario's radius (a map of segments: the
    floor) in one slab; MuJoCo's contact depth is that radius less the segment's distance to the footprint (exact,
    from the obstacles)."""
    segments = load_scenario("squares").for_whole_arm()
    assert segments.link_radius_m == 0.0
    floor = mjcf.plant(PAPER_ROBOT, segments, gravity_mps2=rrpr.paper_gravity_mps2(PAPER_ROBOT), plane=True).model
    names = [mujoco.mj_id2name(floor, mujoco.mjtObj.mjOBJ_GEOM, g) for g in range(floor.ngeom)]
    assert not {"shaft", "tool", "column"} & set(names)
    link = mujoco.mj_name2id(floor, mujoco.mjtObj.mjOBJ_GEOM, "link2_end")
    assert floor.geom_size[link, 0] == mjcf.PLANE_RADIUS_FLOOR_M
    r = 0.02
    sc = dataclasses.replace(segments, link_radius_m=r)
    plant = mjcf.plant(PAPER_ROBOT, sc, gravity_mps2=rrpr.paper_gravity_mps2(PAPER_ROBOT), plane=True)
    q, _, _ = random_states(PAPER_ROBOT, 3000, seed=2)
    base, elbow, hand = link_points(q[:, :2], sc.arm)
    dist = np.stack([np.stack([ob.segments_distance(a, b) for ob in sc.obstacles], -1)
                     for a, b in ((base, elbow), (elbow, hand))], 1)  # (N, 2, M)
    depth = np.clip(r - dist, 0.0, None).max(axis=(1, 2))
    exact = (dist > 0).all(axis=(1, 2))
    ours, pairs_ok = mujoco_depth(plant, q)
    assert pairs_ok and np.count_nonzero(exact & (depth > 2e-4)) > 5
    np.testing.assert_allclose(ours[exact], depth[exact], rtol=0, atol=1e-5)
    assert np.all(ours[~exact] > 0)  # a segment inside a footprint: a contact


def test_tall_obstacles_reach_above_the_robot():
    sc = load_scenario("circles").for_whole_arm()  # no [cell]: every obstacle as tall as the cell
    plant = mjcf.plant(PAPER_ROBOT, sc, gravity_mps2=rrpr.GRAVITY_DOWN_MPS2)
    m = plant.model
    for g in np.flatnonzero(plant.geom_obstacle >= 0):
        lo, hi = m.geom_pos[g, 2] - m.geom_size[g, 1], m.geom_pos[g, 2] + m.geom_size[g, 1]
        assert lo == 0.0
        assert hi == pytest.approx(PAPER_ROBOT.flange_z_m + PAPER_ROBOT.shaft_length_m + mjcf.TALL_MARGIN_M)


def test_bad_input():
    with pytest.raises(ValueError, match="moving obstacles"):
        mjcf.mjcf_text(PAPER_ROBOT, load_scenario("circles_crossing"), gravity_mps2=rrpr.GRAVITY_DOWN_MPS2)
    with pytest.raises(ValueError, match="payload_kg"):
        mjcf.mjcf_text(PAPER_ROBOT, gravity_mps2=rrpr.GRAVITY_DOWN_MPS2, payload_kg=-1)
    with pytest.raises(ValueError, match="gravity_mps2"):
        mjcf.mjcf_text(PAPER_ROBOT, gravity_mps2=(0, 9.8))
    with pytest.raises(TypeError, match="robot"):
        mjcf.mjcf_text("paper", gravity_mps2=rrpr.GRAVITY_DOWN_MPS2)
