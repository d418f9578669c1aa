"""An independent geometric oracle the tests share: the obstacles as shapely regions that bracket the exact ones."""

import shapely

from scara.geometry.obstacles import SHAPELY_QUAD_SEGS as QUAD_SEGS  # shapely's segments per quarter circle


def shapely_bracket(obstacles, radius_m: float = 0.0, quad_segs: int = QUAD_SEGS):
    """The union of the obstacles (grown by ``radius_m``) as two shapely regions, inner <= exact <= outer.

    A circle or round corner becomes a regular polygon with its vertices on
    the arc (inscribed); scaling its radius by 1 / cos(half the vertex angle)
    puts the arc inside instead (circumscribed). Polygons without growth are
    exact (each obstacle's :meth:`~scara.geometry.obstacles.Obstacle.to_shapely`).
    """
    inner = [ob.to_shapely(radius_m, quad_segs=quad_segs) for ob in obstacles]
    outer = [ob.to_shapely(radius_m, quad_segs=quad_segs, circumscribed=True) for ob in obstacles]
    return shapely.union_all(inner), shapely.union_all(outer)


def obstacle_shape(ob, quad_segs: int = QUAD_SEGS):
    """One obstacle as a shapely polygon: exact for polygons and rectangles, inscribed for a circle (within 1e-6 m)."""
    return ob.to_shapely(quad_segs=quad_segs)
