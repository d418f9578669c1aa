"""An independent geometric oracle the tests share: the obstacles as shapely regions that bracket the exact ones."""

import math

import shapely

from scara.geometry.obstacles import Circle

QUAD_SEGS = 256  # shapely's segments per quarter circle


def shapely_bracket(obstacles, radius_m: float = 0.0, quad_segs: int = QUAD_SEGS):
    """The union of the obstacles (grown by ``radius_m``) as two shapely regions, inner <= exact <= outer.

    A circle or round corner becomes a regular polygon with its vertices on
    the arc (inscribed); scaling its radius by 1 / cos(half the vertex angle)
    puts the arc inside instead (circumscribed). Polygons without growth are exact.
    """
    grow = 1.0 / math.cos(math.pi / (4 * quad_segs))
    inner, outer = [], []
    for ob in obstacles:
        if isinstance(ob, Circle):
            c = shapely.Point(ob.center)
            inner.append(c.buffer(ob.radius + radius_m, quad_segs=quad_segs))
            outer.append(c.buffer((ob.radius + radius_m) * grow, quad_segs=quad_segs))
        else:
            poly = shapely.Polygon(ob.as_polygon().array)
            inner.append(poly.buffer(radius_m, quad_segs=quad_segs) if radius_m else poly)
            outer.append(poly.buffer(radius_m * grow, quad_segs=quad_segs) if radius_m else poly)
    return shapely.union_all(inner), shapely.union_all(outer)


def obstacle_shape(ob, quad_segs: int = QUAD_SEGS):
    """One obstacle as a shapely polygon: exact for polygons and rectangles, inscribed for a circle (within 1e-6 m)."""
    if isinstance(ob, Circle):
        return shapely.Point(ob.center).buffer(ob.radius, quad_segs=quad_segs)
    return shapely.Polygon(ob.as_polygon().array)
