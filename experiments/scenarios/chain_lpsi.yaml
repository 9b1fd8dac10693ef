# String stability of an l-psi chain (README "String stability of chains",
# docs/equations.md section 18): 61 robots, each keeping (l, psi) =
# (0.2 m, 180 deg) to the one before, d = 0.05 m, no drive limits. Each link
# multiplies a fast change of its predecessor's yaw rate by l / d = 4, so
# even the rounding of the start (a yaw rate of 2.5e-31 rad/s at r4) grows
# four-fold per robot, and the run ends as invalid at 0.11 s, before the
# leader's turn at 2.3 s: the tail's wheels pass the 10^3 m/s envelope.
#   lcform run chain_lpsi.yaml --set simulation.string_stability_from=0        # (a) the rounding's growth
#   lcform run chain_lpsi.yaml --set 'robot_defaults.limits={v_max: 0.5, omega_max: 4.0, wheel_speed_max: 0.6}'  # (b)
# summary.json's string_stability has each robot's peaks and ratios.
name: chain_lpsi
description: 61 robots in an l-psi chain, each 0.2 m straight behind the one before (README "String stability of chains")
seed: 1
simulation: {dt: 0.01, duration: 20, settling_time: 2.0}
world: {target: null}
robot_defaults: {radius: 0.05, head_offset: 0.05, wheel_separation: 0.1}
leader:
  # Straight for 2.3 s, then a 30-degree left turn of radius 2 m at 0.2 m/s
  # (0.1 rad/s for 5.2 s), then straight again.
  reference: {type: waypoints, points: [[1.0, 0.0], [9.660254037844386, 5.0]], turn_radius: 2.0, speed: 0.2}
  tracking: {type: kanayama, k1: 2.0, k2: 25.0, k3: 10.0}
robots:
  - {name: r1, pose: [0.0, 0.0, 0.0]}
  - {name: r2, pose: setpoints}
  - {name: r3, pose: setpoints}
  - {name: r4, pose: setpoints}
  - {name: r5, pose: setpoints}
  - {name: r6, pose: setpoints}
  - {name: r7, pose: setpoints}
  - {name: r8, pose: setpoints}
  - {name: r9, pose: setpoints}
  - {name: r10, pose: setpoints}
  - {name: r11, pose: setpoints}
  - {name: r12, pose: setpoints}
  - {name: r13, pose: setpoints}
  - {name: r14, pose: setpoints}
  - {name: r15, pose: setpoints}
  - {name: r16, pose: setpoints}
  - {name: r17, pose: setpoints}
  - {name: r18, pose: setpoints}
  - {name: r19, pose: setpoints}
  - {name: r20, pose: setpoints}
  - {name: r21, pose: setpoints}
  - {name: r22, pose: setpoints}
  - {name: r23, pose: setpoints}
  - {name: r24, pose: setpoints}
  - {name: r25, pose: setpoints}
  - {name: r26, pose: setpoints}
  - {name: r27, pose: setpoints}
  - {name: r28, pose: setpoints}
  - {name: r29, pose: setpoints}
  - {name: r30, pose: setpoints}
  - {name: r31, pose: setpoints}
  - {name: r32, pose: setpoints}
  - {name: r33, pose: setpoints}
  - {name: r34, pose: setpoints}
  - {name: r35, pose: setpoints}
  - {name: r36, pose: setpoints}
  - {name: r37, pose: setpoints}
  - {name: r38, pose: setpoints}
  - {name: r39, pose: setpoints}
  - {name: r40, pose: setpoints}
  - {name: r41, pose: setpoints}
  - {name: r42, pose: setpoints}
  - {name: r43, pose: setpoints}
  - {name: r44, pose: setpoints}
  - {name: r45, pose: setpoints}
  - {name: r46, pose: setpoints}
  - {name: r47, pose: setpoints}
  - {name: r48, pose: setpoints}
  - {name: r49, pose: setpoints}
  - {name: r50, pose: setpoints}
  - {name: r51, pose: setpoints}
  - {name: r52, pose: setpoints}
  - {name: r53, pose: setpoints}
  - {name: r54, pose: setpoints}
  - {name: r55, pose: setpoints}
  - {name: r56, pose: setpoints}
  - {name: r57, pose: setpoints}
  - {name: r58, pose: setpoints}
  - {name: r59, pose: setpoints}
  - {name: r60, pose: setpoints}
  - {name: r61, pose: setpoints}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r3, leaders: [r2], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r4, leaders: [r3], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r5, leaders: [r4], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r6, leaders: [r5], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r7, leaders: [r6], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r8, leaders: [r7], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r9, leaders: [r8], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r10, leaders: [r9], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r11, leaders: [r10], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r12, leaders: [r11], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r13, leaders: [r12], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r14, leaders: [r13], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r15, leaders: [r14], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r16, leaders: [r15], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r17, leaders: [r16], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r18, leaders: [r17], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r19, leaders: [r18], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r20, leaders: [r19], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r21, leaders: [r20], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r22, leaders: [r21], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r23, leaders: [r22], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r24, leaders: [r23], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r25, leaders: [r24], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r26, leaders: [r25], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r27, leaders: [r26], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r28, leaders: [r27], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r29, leaders: [r28], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r30, leaders: [r29], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r31, leaders: [r30], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r32, leaders: [r31], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r33, leaders: [r32], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r34, leaders: [r33], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r35, leaders: [r34], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r36, leaders: [r35], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r37, leaders: [r36], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r38, leaders: [r37], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r39, leaders: [r38], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r40, leaders: [r39], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r41, leaders: [r40], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r42, leaders: [r41], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r43, leaders: [r42], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r44, leaders: [r43], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r45, leaders: [r44], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r46, leaders: [r45], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r47, leaders: [r46], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r48, leaders: [r47], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r49, leaders: [r48], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r50, leaders: [r49], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r51, leaders: [r50], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r52, leaders: [r51], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r53, leaders: [r52], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r54, leaders: [r53], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r55, leaders: [r54], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r56, leaders: [r55], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r57, leaders: [r56], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r58, leaders: [r57], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r59, leaders: [r58], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r60, leaders: [r59], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
    - {robot: r61, leaders: [r60], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
