# the preset's k_psi dt = 60 * 0.02 = 1.2
name: scn_gain_kdt_preset
simulation: {dt: 0.02, duration: 30}
world:
  target: [4.0, 0.0]
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: setpoints}
  - {name: r3, pose: setpoints}
leader:
  reference: {type: limit_cycle, r_v: 1.0}
  tracking: {type: kanayama}
formation: {preset: SB12C_SB13SB23C, l12: 0.2, psi12_deg: 260, l13: 0.2, l23: 0.2, k_psi: 60}
