# The varying-agents figure (paper Fig. 5): populations trained at the default density,
# tested with other initial numbers of agents (defaults: Roundabout 40, Intersection 30,
# Parking Lot 10).
title: "Generalisation: success rate with a different number of agents at test time"
episodes: 20
tests:
  - {}
  - {agents: 10, scenarios: [roundabout, intersection]}
  - {agents: 20, scenarios: [roundabout, intersection]}
  - {agents: 30, scenarios: [roundabout, intersection]}
  - {agents: 40, scenarios: [roundabout, intersection]}
  - {agents: 48, scenarios: [roundabout, intersection]}
  - {agents: 4, scenarios: [parkinglot]}
  - {agents: 6, scenarios: [parkinglot]}
  - {agents: 8, scenarios: [parkinglot]}
  - {agents: 10, scenarios: [parkinglot]}
  - {agents: 11, scenarios: [parkinglot]}
profiles:
  full:
    algorithms: [ipo, mfpo, cl, copo]
    scenarios: [roundabout, intersection, parkinglot]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7]
    steps: 1000000
    concurrent: 8
    workers: 4
    out: ../results/table1-full    # tests the populations of Table 1
  reduced:
    algorithms: [ipo, copo]
    scenarios: [intersection]
    seeds: [0, 1, 2]
    steps: 300000
    concurrent: 1
    workers: 2
    out: ../results/table1-reduced
  # Tests the populations of table1's local_1m (trains any cell not yet there, one at a
  # time with 2 workers; pick cells with --scenarios / --algorithms / --seeds).
  local_1m:
    algorithms: [ipo, mfpo, cl, copo]
    scenarios: [roundabout, intersection, parkinglot]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7]
    steps: 1000000
    concurrent: 1
    workers: 2
    out: ../results/table1-local-1m
