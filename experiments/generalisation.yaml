# The generalisation table (paper appendix, docs/spec.md 3): the trained IPO and CoPO populations
# with 25 / 50 / 75 % of the vehicles driven by the heuristic (IDM) driver instead. The
# success rate counts every vehicle of the episode.
title: "Generalisation: learned populations mixed with heuristic vehicles"
episodes: 20
tests:
  - {}
  - {heuristic_fraction: 0.25}
  - {heuristic_fraction: 0.5}
  - {heuristic_fraction: 0.75}
profiles:
  full:
    algorithms: [ipo, copo]
    scenarios: [roundabout, intersection, tollgate, bottleneck, parkinglot]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7]
    steps: 1000000
    concurrent: 8
    workers: 4
    out: ../results/table1-full    # tests the populations of Table 1
  reduced:
    algorithms: [ipo, copo]
    scenarios: [intersection, roundabout]
    seeds: [0, 1, 2]
    steps: 300000
    concurrent: 1
    workers: 2
    out: ../results/table1-reduced
  # Tests the populations of table1's local_1m (trains any cell not yet there, one at a
  # time with 2 workers; pick cells with --scenarios / --algorithms / --seeds).
  local_1m:
    algorithms: [ipo, copo]
    scenarios: [roundabout, intersection, tollgate, bottleneck, parkinglot]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7]
    steps: 1000000
    concurrent: 1
    workers: 2
    out: ../results/table1-local-1m
