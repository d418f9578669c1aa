"""Online replanning around moving obstacles (dynamic roadmaps)."""
