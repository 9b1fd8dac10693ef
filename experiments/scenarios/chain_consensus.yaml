# String stability of a consensus chain (README "String stability of
# chains", docs/equations.md section 18): 61 robots, each keeping its head
# point 0.25 m behind its predecessor's head (the l-psi chain's spacing,
# chain_lpsi.yaml) in the team leader's frame, with the leader's velocity
# fed forward (the default). Behind the same turn as chain_lpsi.yaml, the
# yaw rate is not amplified along the chain; the displacement errors grow
# by the lag of each link's offset rotation (docs/equations.md section 16.2).
#   lcform run chain_consensus.yaml            # (c)
name: chain_consensus
description: 61 robots in a consensus chain, each keeping its head 0.25 m behind its predecessor's in the leader's frame (README "String stability of chains")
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
    - {robot: r2, leaders: [r1], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r3, leaders: [r2], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r4, leaders: [r3], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r5, leaders: [r4], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r6, leaders: [r5], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r7, leaders: [r6], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r8, leaders: [r7], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r9, leaders: [r8], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r10, leaders: [r9], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r11, leaders: [r10], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r12, leaders: [r11], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r13, leaders: [r12], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r14, leaders: [r13], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r15, leaders: [r14], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r16, leaders: [r15], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r17, leaders: [r16], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r18, leaders: [r17], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r19, leaders: [r18], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r20, leaders: [r19], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r21, leaders: [r20], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r22, leaders: [r21], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r23, leaders: [r22], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r24, leaders: [r23], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r25, leaders: [r24], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r26, leaders: [r25], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r27, leaders: [r26], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r28, leaders: [r27], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r29, leaders: [r28], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r30, leaders: [r29], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r31, leaders: [r30], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r32, leaders: [r31], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r33, leaders: [r32], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r34, leaders: [r33], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r35, leaders: [r34], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r36, leaders: [r35], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r37, leaders: [r36], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r38, leaders: [r37], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r39, leaders: [r38], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r40, leaders: [r39], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r41, leaders: [r40], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r42, leaders: [r41], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r43, leaders: [r42], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r44, leaders: [r43], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r45, leaders: [r44], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r46, leaders: [r45], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r47, leaders: [r46], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r48, leaders: [r47], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r49, leaders: [r48], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r50, leaders: [r49], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r51, leaders: [r50], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r52, leaders: [r51], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r53, leaders: [r52], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r54, leaders: [r53], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r55, leaders: [r54], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r56, leaders: [r55], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r57, leaders: [r56], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r58, leaders: [r57], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r59, leaders: [r58], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r60, leaders: [r59], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
    - {robot: r61, leaders: [r60], law: {type: consensus, k: 2.0, frame: leader, offsets: [[-0.25, 0.0]]}}
