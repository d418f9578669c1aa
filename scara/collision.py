"""The exact segment tests under their former name (``scara.collision.segments_free``);
the code lives in :mod:`scara.geometry.segments`."""

from .geometry.segments import (segments_blocker, segments_free, segments_hit_circle, segments_hit_convex_polygon, segments_hit_obstacle,
                                segments_hit_polygon, segments_hit_rectangle, segments_in_reach)

__all__ = ["segments_blocker", "segments_free", "segments_hit_circle", "segments_hit_convex_polygon", "segments_hit_obstacle",
           "segments_hit_polygon", "segments_hit_rectangle", "segments_in_reach"]
