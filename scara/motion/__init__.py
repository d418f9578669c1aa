"""From a planned path to a timed motion: path geometry, time scaling, joint quantities and torques."""
