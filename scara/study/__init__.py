"""Studies: grids of many plans (:mod:`scara.study.sweep`) and tables of online episodes
(:mod:`scara.study.episodes`), run in parallel by one runner (:mod:`scara.study.runner`), written as tables."""
