# Comparison (doc/comparison.md), plant (b): a linear SISO plant of Noguchi's random search
# (Sec. 3.5, Table 1, No. 1): P(s) = (-73.4252 s - 12.1593)/(-20.3120 s^2 + 34.0915 s - 11.8931),
# open-loop unstable, minimum phase, with the search's loop: K_fb = (0.505 s + 0.5)/(0.01 s + 1),
# L(s) = s^2/25 + 2 s/5 + 1, f(s) = (s + 5)^2, r = sin(2 pi t/5), Ts = 1 ms (Sec. 3.5's setting),
# horizon 300 s instead of 1000 s. The linear laws use the search's gains (pit_fel alpha = 100;
# pit_fel_improved and vfel variable, sigma = 1e4, ell = L and monic L as the search's defaults).
# The NN laws (never run on such a plant) keep Morita's hyper-parameters (Sec. 5.2: 10 hidden
# neurons, eta = 0.004, alpha = 0.001, Delta W(0) = 700 U[0,1)) with normalised inputs; the
# offline and integrated laws start from the weights nn_online learned over this run
# (config/comparison.yaml trains them first). Active: vfel.
description: "Comparison (b): random-search plant No. 1 of Noguchi Table 1, linear FEL family vs NN laws"
thesis: "Noguchi 2011 Sec. 3.5, Table 1 (plant, loop); Morita 2022 Sec. 5.2 (NN hyper-parameters)"
simulation:
  Ts: 0.001
  horizon: 300.0
  decimation: 10
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last10s, kind: rms, signal: e, from: 290.0}
plant:
  type: lti
  tf: {num: [-73.4252, -12.1593], den: [-20.3120, 34.0915, -11.8931]}
reference:
  type: sine
  amplitude: 1.0
  period: 5.0
feedback_controller:
  type: tf
  K: {num: [0.505, 0.5], den: [0.01, 1]}
  discretization: foh
compensator:
  prefilter: [0.04, 0.4, 1]
  law: vfel
  laws:
    fb_only: {}
    pit_fel: {alpha: 100, f: [1, 10, 25]}
    pit_fel_improved: {gain: variable, sigma: 1.0e4, f: [1, 10, 25], ell: [0.04, 0.4, 1], regressor_hold: zoh}
    vfel: {gain: variable, sigma: 1.0e4, f: [1, 10, 25], ell: [1, 10, 25], rho_bar: 2, regressor_hold: zoh}
    nn_online:
      {hidden: 10, eta: 0.004, alpha: 0.001, seed: 1, init_dw_scale: 700.0, input_scaling: normalised}
    nn_integrated:
      {hidden: 10, eta: 0.004, alpha: 0.001, n_epsilon: 10, epsilon: 1.0e-4, input_scaling: normalised}
