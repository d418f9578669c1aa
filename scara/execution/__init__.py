"""Execution: planned motions run in a physics simulator (MuJoCo), which judges them: tracking, torques, contacts.

:mod:`scara.execution.mjcf` writes the robot and its cell as a MuJoCo model; :mod:`scara.execution.simulate` runs a
reference through it under a digital controller (feed-forward inverse dynamics plus PD).
"""
