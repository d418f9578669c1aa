"""Studies: grids of many plans (:mod:`scara.study.sweep`), run in parallel, written as tables."""
