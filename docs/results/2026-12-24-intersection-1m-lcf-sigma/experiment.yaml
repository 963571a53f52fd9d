# Issue 27 part 4: CoPO on the Intersection, seed 0, 1M env steps, with the reference
# settings and both forms of the LCF meta step's angle (algorithm.lcf_sigma_scaled false:
# the scripts' psi = mu pi/2 + sigma eps; true: psi = (mu + sigma eps) pi/2). Both trials were
# started on 2026-12-24 before the rules of issue 22 entered the default world, so they ran
# those rules' stored values: the `set` below names them, so that the experiment tests the
# populations in the world they learned in (and refuses nothing).
title: "Intersection, 1M env steps: CoPO with both forms of the LCF noise's scale"
episodes: 20
tests:
  - {}
  - {checkpoint: best}
profiles:
  scripts_form:
    settings: reference
    algorithms: [copo]
    scenarios: [intersection]
    seeds: [0]
    steps: 1000000
    concurrent: 1
    workers: 2
    set: {env.reference_lane_nearest: true, env.lane_surface_exact_arcs: true, env.negative_road_reward_flip: false, env.freeze_on_contact: true, env.success_before_failure: false, env.toll_exit_ends_next_step: false, env.dying_leaves_before_step: false, env.lidar_cast_every_beam: true, env.parking_space_reserve_on_spawn: true}
    out: ../../../results/intersection-1m-reference
  sigma_scaled:
    settings: reference
    algorithms: [copo]
    scenarios: [intersection]
    seeds: [0]
    steps: 1000000
    concurrent: 1
    workers: 2
    set: {algorithm.lcf_sigma_scaled: true, env.reference_lane_nearest: true, env.lane_surface_exact_arcs: true, env.negative_road_reward_flip: false, env.freeze_on_contact: true, env.success_before_failure: false, env.toll_exit_ends_next_step: false, env.dying_leaves_before_step: false, env.lidar_cast_every_beam: true, env.parking_space_reserve_on_spawn: true}
    out: ../../../results/intersection-1m-reference-sigma-scaled
