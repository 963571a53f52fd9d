# Paper Table 2, the ablations of global coordination (docs/spec.md 2.4): (a) CoPO with a fixed LCF
# distribution N(0, 0.1^2) and no meta update, (b) IPO maximising the global reward,
# (c) IPO maximising the neighbourhood reward; CoPO itself for comparison. Each tested as
# Table 1's cells are: at the end of training and at the checkpoint of the highest smoothed
# training success (measures M1 and M3 of docs/spec.md 3.2; M2 comes from progress.csv).
title: "Paper Table 2: ablations of CoPO's global coordination"
episodes: 20
tests:
  - {}
  - {checkpoint: best}
profiles:
  full:
    algorithms: [copo_fixed_lcf, ipo_global, ipo_neighbour, copo]
    scenarios: [roundabout, intersection, tollgate, bottleneck, parkinglot]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7]
    steps: 1000000
    concurrent: 8
    workers: 4
    out: ../results/table1-full    # shares the CoPO populations of Table 1
  reduced:
    algorithms: [copo_fixed_lcf, ipo_global, ipo_neighbour, copo]
    scenarios: [intersection]
    seeds: [0, 1, 2]
    steps: 300000
    concurrent: 1
    workers: 2
    out: ../results/table1-reduced
  # This 2-core machine, one 1M-step trial at a time with 2 workers; pick cells with
  # --scenarios / --algorithms / --seeds. Shares the CoPO populations of table1's local_1m.
  local_1m:
    algorithms: [copo_fixed_lcf, ipo_global, ipo_neighbour, copo]
    scenarios: [roundabout, intersection, tollgate, bottleneck, parkinglot]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7]
    steps: 1000000
    concurrent: 1
    workers: 2
    out: ../results/table1-local-1m
