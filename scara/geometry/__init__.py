"""Plane geometry: obstacles, exact segment tests, polylines and arcs (no planning)."""
