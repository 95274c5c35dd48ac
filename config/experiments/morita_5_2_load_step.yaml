# Morita 2022, Ch. 5.4.2/5.4.4 (Fig. 5.6-5.10): the load inertia steps J_L = J_M -> 10 J_M at
# t = 15 s. Three laws, one run each (--set compensator.law=nn_online|nn_offline|nn_integrated):
#   nn_online     eta = 0.004, alpha = 0.001, from the seeded initialisation
#   nn_offline    the trained weights (40 s of online learning, morita_5_1_online.yaml), frozen
#   nn_integrated eta = 0.004, alpha = 0.001, N_eps = 10, epsilon = 1e-4 deg, trained w, v = 0
# Metrics (ours, the thesis defines none): settling time = last exit from |e| <= 1e-3 deg in each
# segment [0, 15) and [15, 30) (the segment length if never settled); max steady-state error =
# max |e| after settling (second half of the segment if not settled), and max |e| over the last
# second of each segment; signed peak e in 15.0-15.6 s.
# Thesis (5.4.4): before: online 13.38 s / 0.0008 deg, offline 1.05 s / 0.0002, integrated
# 1.41 s / 0.0001; after: online 4.84 s / 0.0010, offline > 15 s / 0.0040, integrated 1.16 s / 0.0001.
description: "Morita Ch. 5.4.2 -- load step J_M -> 10 J_M at 15 s; online / offline / integrated"
thesis: "Morita 2022, Sec. 5.4.2-5.4.4, Fig. 5.6-5.10"
simulation:
  Ts: 0.001
  horizon: 30.0
  decimation: 10
  events:
    - {t: 15.0, plant_parameter: J_L, value: 2.25e-6}   # 10 J_M
  metrics:
    - {name: settling_time_before, kind: settling_time, signal: e, from: 0.0, to: 15.0, band: 1.7453292519943296e-05}
    - {name: settling_time_after, kind: settling_time, signal: e, from: 15.0, to: 30.0, band: 1.7453292519943296e-05}
    - {name: steady_max_e_before_deg, kind: steady_state_max_abs, signal: e, from: 0.0, to: 15.0, band: 1.7453292519943296e-05, scale: 57.29577951308232}
    - {name: steady_max_e_after_deg, kind: steady_state_max_abs, signal: e, from: 15.0, to: 30.0, band: 1.7453292519943296e-05, scale: 57.29577951308232}
    - {name: max_e_last1s_before_deg, kind: max_abs, signal: e, from: 14.0, to: 15.0, scale: 57.29577951308232}
    - {name: max_e_last1s_after_deg, kind: max_abs, signal: e, from: 29.0, to: 30.0, scale: 57.29577951308232}
    - {name: peak_e_after_change_deg, kind: peak, signal: e, from: 15.0, to: 15.6, scale: 57.29577951308232}
    - {name: max_abs_u_ff_15_15p6, kind: max_abs, signal: u_ff, from: 15.0, to: 15.6}
    - {name: rms_u_fb_before, kind: rms, signal: u_fb, from: 0.0, to: 15.0}
    - {name: rms_u_fb_after, kind: rms, signal: u_fb, from: 15.0, to: 30.0}
plant:
  type: dc_servo
  J_L_ratio: 1.0
reference:
  type: sine
  amplitude: 1.5707963267948966   # 90 deg [rad]
  frequency: 1.0
feedback_controller:
  type: pole_placement_pid
  K_t: 0.0181
  R: 12.4
  J: 4.5e-7        # design inertia 2 J_M
  alpha: 0.05
  zeta: 1.0
  omega_n: 700.0
compensator:
  law: nn_integrated
  laws:
    fb_only: {use_prefilter: false}
    nn_online:
      {hidden: 10, eta: 0.004, alpha: 0.001, seed: 1, init_dw_scale: 700.0, input_scaling: normalised}
    nn_offline:
      {hidden: 10, input_scaling: normalised, weights_file: data/morita/trained_weights.json}
    nn_integrated:
      hidden: 10
      eta: 0.004
      alpha: 0.001
      n_epsilon: 10
      epsilon_deg: 1.0e-4
      input_scaling: normalised
      weights_file: data/morita/trained_weights.json
