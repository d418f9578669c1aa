"""Every figure and animation: maps and roadmaps, the arm, the hand-only plan beside the whole-arm one, timing,
convergence and online episodes (matplotlib).

Nothing here plans or times a motion: each function draws what it is given (the notebooks' back-ends in
:mod:`scara.replication` compute it).
"""
