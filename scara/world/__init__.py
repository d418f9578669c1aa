"""Scenario files: the map, the query and where the arm stands (no planning)."""
