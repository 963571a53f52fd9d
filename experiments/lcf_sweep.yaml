# The LCF sweep (paper Fig. 3, docs/spec.md 2.4): IPO trained with phi ~ U(0, 90 deg) given as an
# observation (ipo_lcf_sweep), then tested with one fixed LCF for every agent.
title: "LCF sweep: one fixed LCF for the whole population (paper Fig. 3)"
episodes: 20
tests:
  - {lcf: 0}
  - {lcf: 15}
  - {lcf: 30}
  - {lcf: 45}
  - {lcf: 60}
  - {lcf: 75}
  - {lcf: 90}
profiles:
  # The paper ran this on a smaller Roundabout; ours is the default one.
  full:
    algorithms: [ipo_lcf_sweep]
    scenarios: [roundabout]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7]
    steps: 1000000
    concurrent: 8
    workers: 4
    out: ../results/lcf_sweep-full
  reduced:
    algorithms: [ipo_lcf_sweep]
    scenarios: [roundabout]
    seeds: [0, 1, 2]
    steps: 300000
    concurrent: 1
    workers: 2
    out: ../results/lcf_sweep-reduced
  # This 2-core machine, one 1M-step trial at a time with 2 workers (pick seeds with --seeds).
  local_1m:
    algorithms: [ipo_lcf_sweep]
    scenarios: [roundabout]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7]
    steps: 1000000
    concurrent: 1
    workers: 2
    out: ../results/lcf_sweep-local-1m
