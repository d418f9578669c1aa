"""Every figure and animation: maps and roadmaps, the arm, timing, convergence and online episodes (matplotlib).

Nothing here plans or times a motion: each function draws what it is given.
"""
