# Paper Table 1 and the radar chart (paper Fig. 4): IPO, MFPO, CL and CoPO, each tested on
# 20 stochastic episodes at the end of training (CoPO with its learned LCF) and at the
# checkpoint of the highest smoothed training success (measures M1 and M3 of docs/spec.md
# 3.2; M2 comes from progress.csv).
title: "Paper Table 1: success, efficiency and safety of IPO, MFPO, CL and CoPO"
episodes: 20
tests:
  - {}
  - {checkpoint: best}
profiles:
  # The paper's protocol: 5 scenarios, 8 seeds, 1M env steps each (40 trials). Sized for a
  # 64-core machine: 8 trials at once with 4 rollout workers each.
  full:
    algorithms: [ipo, mfpo, cl, copo]
    scenarios: [roundabout, intersection, tollgate, bottleneck, parkinglot]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7]
    steps: 1000000
    concurrent: 8
    workers: 4
    out: ../results/table1-full
  # This 2-core machine: the two densest scenarios, 3 seeds, 300k env steps (24 trials of
  # about 7-12 minutes each, one at a time).
  reduced:
    algorithms: [ipo, mfpo, cl, copo]
    scenarios: [intersection, roundabout]
    seeds: [0, 1, 2]
    steps: 300000
    concurrent: 1
    workers: 2
    out: ../results/table1-reduced
  # The paper's protocol on one small machine: every cell at 1M env steps, one trial at a
  # time with 2 workers (IPO about 25 min here, CoPO about 50); pick cells with
  # --scenarios / --algorithms / --seeds, and rerun to resume or add cells.
  local_1m:
    algorithms: [ipo, mfpo, cl, copo]
    scenarios: [roundabout, intersection, tollgate, bottleneck, parkinglot]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7]
    steps: 1000000
    concurrent: 1
    workers: 2
    out: ../results/table1-local-1m
  # The Tollgate and the Bottleneck as MetaDrive's master built them from 2022-07-22, the
  # Merge and Split blocks' centre line broken (env.broken_merge_split_centre_line), which
  # the CoPO repository's benchmark of October 2022 very probably ran on (docs/simulator.md
  # "Known differences"); otherwise local_1m.
  local_1m_master_2022_10:
    set:
      env.broken_merge_split_centre_line: true
    algorithms: [ipo, mfpo, cl, copo]
    scenarios: [tollgate, bottleneck]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7]
    steps: 1000000
    concurrent: 1
    workers: 2
    out: ../results/table1-local-1m-master-2022-10
