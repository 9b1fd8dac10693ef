# fuzz_step finding: the safety monitor allocates inside the step: the distance from a robot
# to the polygon's convex pieces goes through FCL's libccd GJK (GJKInitializer<Sphere>::
# createGJKObject allocates at every query; SafetyProbe::measure must not allocate).
name: fuzz_step
seed: 52392
simulation: {dt: 0.0050000000000000001, duration: 0.16, integrator: exact, record_every: 4, settling_time: 0.019450980392156862, stop_on_collision: false, stop_at_target: false}
world:
  target: [1.3456511992888369, -1.2709646973860795]
  obstacles: [{type: circle, center: [0.48832871020763102, -2.4233258291400803], radius: 0.32180376897840846}, {type: polygon, points: [[1.4458270599806047, -1.1062787235028184], [1.2345814677375093, -0.80832111619501379], [0.77284838290751723, -1.1001041579936282], [1.0419120855891311, -1.6473764005337466], [1.2439455936387582, -1.3710260408981392]]}]
robot_defaults: {limits: {v_max: 4.4293430991073466, accel_max: 10, wheel_speed_max: 0.21213203435596426}, head_offset: 0.022899748226138706}
leader: {reference: {type: circle, speed: 0.70515907530327304, clockwise: true}, tracking: {type: kanayama, k1: 6.1239032578011754, k2: 35.355339059327378, k3: 2.1022410381342862}}
robots:
  - {name: r1, pose: [0, 0, 0], limits: {}}
  - {name: r2, pose: setpoints}
formation: {followers: [{robot: r2, leaders: [r1], law: {type: consensus, frame: world, feedforward: true, d_min: 0.00035355339059327381, v_bound: 0.03125, omega_bound: 2.0672159914549475}}]}
formation_schedule: [{on: cycle_enter, followers: []}]
