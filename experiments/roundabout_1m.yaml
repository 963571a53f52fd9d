# Issue 12 part 4, "the Roundabout as time allows": IPO against CoPO on the Roundabout at the
# paper's budget (1M env steps per trial, 3 seeds), in the MetaDrive-faithful world, with the
# CoPO repository's settings (profiles/reference.txtpb, docs/spec.md 2.5), the setup behind
# its MetaDrive 0.2.5 benchmark (best training success: CoPO 72.82 %, IPPO 66.43 %; paper
# Table 1, from pgdrive's world of 2021: CoPO 73.67 %, IPO 70.81 %), and with the paper's
# text (profiles/paper.txtpb). The Roundabout holds 40 agents against the Intersection's 30,
# so each trial takes longer: about 30 min for IPO and an hour for CoPO on this 2-core
# machine, one at a time; `copo experiment` resumes across sessions.
title: "Roundabout, 1M env steps: IPO and CoPO"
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
    scenarios: [roundabout]
    seeds: [0, 1, 2]
    steps: 1000000
    concurrent: 1
    workers: 2
    out: ../results/roundabout-1m-reference
  paper:
    settings: paper
    algorithms: [ipo, copo]
    scenarios: [roundabout]
    seeds: [0, 1, 2]
    steps: 1000000
    concurrent: 1
    workers: 2
    out: ../results/roundabout-1m-paper
