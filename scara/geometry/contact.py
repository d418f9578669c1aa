"""What touching means: the depth below which a point on an obstacle's boundary is not inside.

Obstacles are open sets (:mod:`scara.geometry.obstacles`): a path may touch a
boundary but not enter the interior, and rounding on a boundary must not
count as entering. Every exact test of the geometry (points, segments,
capsules, arcs) takes its tolerance from here.
"""

#: Penetration depth [m] below which a point on an obstacle boundary is
#: touching, not colliding.
CONTACT_TOL_M = 1e-9
