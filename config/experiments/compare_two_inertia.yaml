# Comparison (doc/comparison.md), item 2, plant (f): the textbook's two-inertia resonance system
# (Sec. 2.2.1, eqs. (2.50)-(2.54); the two_inertia defaults m1 = 1 kg, m2 = 0.5 kg, k = 200 N/m,
# d = 0.2 N s/m: anti-resonance 20 rad/s, resonance 24.5 rad/s, damping ratio 0.012), a plant
# neither thesis tried. Motor-side output (collocated, relative degree 2, two lightly damped
# zeros: f = (s + 20)^2); config/comparison.yaml also runs the load side (--set
# plant.output=load: relative degree 3, one zero, f = s + 20). PD K_p = 37.5, K_d = 10.5
# (omega_n = 5 rad/s, zeta = 0.7 for the total mass 1.5 kg) on the motor side; on the load side
# (non-collocated) that PD is unstable (closed-loop poles at Re s = +3.3; also K_p = 5, K_d = 3:
# +0.70), so the load side runs with K_p = 1, K_d = 0.5 (Re s = -0.13). L = (s/10 + 1)^3
# (degree 3 for the load side's relative degree), r = 0.1 m sin(2 pi t/2) (3.1 rad/s, below the
# resonance), variable gain sigma = 1e6. Project choices: every number. Active:
# pit_fel_improved.
description: "Comparison (f): two-inertia system, motor- or load-side output, linear FEL family vs NN laws"
thesis: "Control textbook Sec. 2.2.1 (plant); Noguchi 2011 Ch. 3-5 and Morita 2022 Ch. 5 (laws)"
simulation:
  Ts: 0.001
  horizon: 60.0
  decimation: 1
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last10s, kind: rms, signal: e, from: 50.0}
plant:
  type: two_inertia
  output: motor
reference:
  type: sine
  amplitude: 0.1
  period: 2.0
feedback_controller:
  type: pd
  Kp: 37.5
  Kd: 10.5
  tau: 0.005
  discretization: foh
compensator:
  prefilter: [0.001, 0.03, 0.3, 1]    # (s/10 + 1)^3
  law: pit_fel_improved
  laws:
    fb_only: {}
    pit_fel: {alpha: 100, f: [1, 40, 400]}
    pit_fel_improved: {gain: variable, sigma: 1.0e6, f: [1, 40, 400]}
    vfel: {gain: variable, sigma: 1.0e6, f: [1, 40, 400]}
    nn_online:
      {hidden: 10, eta: 0.004, alpha: 0.001, seed: 1, init_dw_scale: 700.0, input_scaling: normalised}
    nn_integrated:
      {hidden: 10, eta: 0.004, alpha: 0.001, n_epsilon: 10, epsilon: 1.0e-5, input_scaling: normalised}
