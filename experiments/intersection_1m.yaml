# Issue 12 part 4: IPO against CoPO on the Intersection at the paper's budget (1M env steps
# per trial, 3 seeds), in the MetaDrive-faithful world, once per settings profile
# (docs/spec.md 2.5). `reference` trains with the CoPO repository's scripts' settings
# (profiles/reference.txtpb, copo's defaults: d_n 40 m, the minibatch-mean LCF estimator, KL coefficient 0.2,
# r_N over MetaDrive's agents after the step), the setup behind its MetaDrive 0.2.5 benchmark
# (CoPO 79.47 %, IPO 71.91 %); `paper` with the paper's text (profiles/paper.txtpb;
# paper Table 1: CoPO 78.97 %, IPO 60.47 %). `pgdrive2021` trains with the
# reference settings in the world the paper's numbers and the authors' published populations
# come from (pgdrive's multi-agent envs of mid 2021: its smaller vehicle, ego-state encoding,
# per-agent toll counter and rules, among them a speed reward of 0.5 instead of 0.1;
# docs/simulator.md); `pgdrive2021_car` the same without the 2021 rules (MetaDrive 0.2.5's
# rewards, slots, on-lane test and lines). `reference_lcf_per_sample` and `reference_radius10`
# train CoPO alone with the reference settings and one of the paper's changed: its per-sample
# LCF estimator, or its 10 m neighbourhood (the paper's CoPO learns an LCF of 70 - 90 degrees,
# the reference one about 30: which change does it?). `reference_sigma_scaled` trains CoPO with
# the reference settings but the paper's scaling of the LCF noise in the meta update
# (algorithm.lcf_sigma_scaled: psi = (mu + sigma eps) pi/2, where the scripts' grad.py forms
# mu pi/2 + sigma eps; docs/spec.md 2.3). Each profile is 6 trials of 25 - 50 min each on this 2-core
# machine, one at a time; `copo experiment` resumes across sessions.
title: "Intersection, 1M env steps: IPO and CoPO"
episodes: 20
# The final population, and the checkpoint of the highest training success (the one the CoPO
# repository's benchmark tests), on the same test episodes.
tests:
  - {}
  - {checkpoint: best}
profiles:
  reference:
    settings: reference
    algorithms: [ipo, copo]
    scenarios: [intersection]
    seeds: [0, 1, 2]
    steps: 1000000
    concurrent: 1
    workers: 2
    out: ../results/intersection-1m-reference
  paper:
    settings: paper
    algorithms: [ipo, copo]
    scenarios: [intersection]
    seeds: [0, 1, 2]
    steps: 1000000
    concurrent: 1
    workers: 2
    out: ../results/intersection-1m-paper
  pgdrive2021:
    settings: reference
    set:
      env.pgdrive_2021_vehicle: true
      env.pgdrive_2021_state_encoding: true
      env.toll_flag_shared_counter: false
      env.pgdrive_2021_rules: true
    algorithms: [ipo, copo]
    scenarios: [intersection]
    seeds: [0, 1, 2]
    steps: 1000000
    concurrent: 1
    workers: 2
    out: ../results/intersection-1m-pgdrive2021
  pgdrive2021_car:
    settings: reference
    set:
      env.pgdrive_2021_vehicle: true
      env.pgdrive_2021_state_encoding: true
      env.toll_flag_shared_counter: false
    algorithms: [ipo, copo]
    scenarios: [intersection]
    seeds: [0, 1, 2]
    steps: 1000000
    concurrent: 1
    workers: 2
    out: ../results/intersection-1m-pgdrive2021-car
  reference_lcf_per_sample:
    settings: reference
    set:
      algorithm.lcf_per_sample: true
    algorithms: [copo]
    scenarios: [intersection]
    seeds: [0, 1, 2]
    steps: 1000000
    concurrent: 1
    workers: 2
    out: ../results/intersection-1m-reference-lcf-per-sample
  reference_radius10:
    settings: reference
    set:
      env.neighbour_radius_m: 10
    algorithms: [copo]
    scenarios: [intersection]
    seeds: [0, 1, 2]
    steps: 1000000
    concurrent: 1
    workers: 2
    out: ../results/intersection-1m-reference-radius10
  reference_sigma_scaled:
    settings: reference
    set:
      algorithm.lcf_sigma_scaled: true
    algorithms: [copo]
    scenarios: [intersection]
    seeds: [0, 1, 2]
    steps: 1000000
    concurrent: 1
    workers: 2
    out: ../results/intersection-1m-reference-sigma-scaled
