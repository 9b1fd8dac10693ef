# fuzz_step finding: three obstacles whose bounding boxes share a centre
# (here concentric discs) make FCL 0.7's DynamicAABBTree recurse without end
# in HierarchyTree::topdown_1 while CollisionWorld is built: a stack overflow
# at set-up of `lcform run` (core/collision/src/collision_world.cpp).
name: fcl_coincident_obstacles
simulation: {dt: 0.01, duration: 5}
world:
  target: [4, 0]
  obstacles:
    - {type: circle, center: [2, 1], radius: 0.1}
    - {type: circle, center: [2, 1], radius: 0.2}
    - {type: circle, center: [2, 1], radius: 0.3}
leader:
  reference: {type: line, speed: 0.2}
  tracking: {type: kanayama}
robots:
  - {name: r1, pose: [0, 0, 0]}
