# fuzz_step finding (planners/src/covering_discs.cpp:133): the limit cycle's cover_aspect
# 4.9e-324 (within its declared range) makes convex_covering_discs cast an infinite slice
# count to int, undefined behaviour (UBSan: inf is outside the range of int); the loader's
# reference check reaches it, so `lcform validate` does.
name: fuzz_step
seed: 5972
simulation: {dt: 0.019434866865033953, duration: 1.8657472190432594, integrator: exact, record_every: 3, settling_time: 0.74362275671641009, stop_on_collision: false, stop_at_target: true, stuck_window: 0, stuck_progress: 0.19413138017853057}
world:
  obstacles: [{type: circle, center: [1.1563379491565571, 2.9118446442601504], radius: 0.066303349355306324}, {type: polygon, points: [[2.8128028299958459, 3.5323405578631979], [2.4399116817606008, 3.4905765624237408], [2.3426193760953966, 2.9908015432597779], [2.7438721112422408, 3.0692301868436975]]}, {type: box, center: [2.4600976577498539, 2.0099981058053622], size: [0.57587029831387804, 0.89017685206378272], angle_deg: 305.83657587548646}, {type: circle, center: [5.8119066054256532, 4.2069354520250286], radius: 0.22905882352941176}, {type: circle, center: [2.5295026261323676, 1.8636116150242303], radius: 0.22905882352941176}]
robot_defaults: {limits: {accel_max: 9.2703135728999779, angular_accel_max: 100}, head_offset: 0.08085938811322195, wheel_separation: 0.082678873884184018}
leader: {reference: {type: limit_cycle, speed: 0.070710678118654766, r_v: 2.3846799420157168, release_angle_deg: 1.189207115002721, cover_aspect: 4.9406564584124654e-324, cover_max_discs: 65, cluster: true, cluster_max_radius: 9.1888303959716193}, tracking: {type: kanayama, k2: 25}}
teams:
  - name: t1
    target: [5.259693730594031, 4.1039674112355149]
    robots:
      - {name: r1, pose: [0, 0, 0]}
      - {name: r2, pose: [-0.34999999999999998, 0.099999999999999992, 0]}
      - {name: r3, pose: [-0.65000000000000002, -0.20000000000000001, 0]}
      - {name: r4, pose: [-0.94999999999999996, 0.099999999999999992, 0]}
      - {name: r5, pose: [-1.25, -0.20000000000000001, 0]}
      - {name: r6, pose: [-1.55, 0.099999999999999992, 0]}
    formation: {followers: [{robot: r2, leaders: [r1], law: {type: consensus}}, {robot: r3, leaders: [r1], law: {type: consensus}}, {robot: r4, leaders: [r1], law: {type: consensus}}, {robot: r5, leaders: [r1], law: {type: consensus}}, {robot: r6, leaders: [r1], law: {type: consensus}}]}
