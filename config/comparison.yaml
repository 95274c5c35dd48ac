# The comparison of doc/comparison.md (issue: both families on the same plants; the forgetting
# gain on drifting plants). Read by scripts/compare.py:
#   python3 scripts/compare.py --doc doc/comparison.md
# Each experiment names an experiment file of config/experiments/, the window over which the
# error RMS is taken (one reference period where the reference is periodic), the segment starts
# (t10 is measured from each; a parameter change starts a segment) and its entries: a law (run
# with --set compensator.law=LAW), --set overrides of the file (`set`), the error measured
# (`target`: w - y for the loops that track the prefiltered reference, r - y for those that
# track r; the FB-only entry with the same target is the baseline), `after` (an entry whose
# saved parameters this one loads; {out} is the experiment's output directory), `figure: false`
# (left out of the figure), `theta_from` (freeze the Θ another entry learned), or `na: reason`
# (a law that cannot run on the plant). An experiment's `set` applies to all its entries;
# `kind: lane` (the model car) gives the second table (max |x0| over the lane amplitude).
# `sweep: true` (the lambda sweeps, entries with `lambda: value`) gives the third table: the floor
# (the last window before the second segment), the re-convergence after it and the jitter of
# Theta over the window `jitter: [t0, t1]`. `true_y: [state columns]` measures the error against
# the noise-free output (the runs with plant.measurement_noise).
experiments:
  - id: servo
    file: config/experiments/compare_servo_jl_step.yaml
    plant: "(a) DC servo, J_L ×10 at 15 s"
    window: 1.0
    segments: [0.0, 15.0]
    sweep: true
    jitter: [13.0, 15.0]
    entries:
      - {id: fb_w, label: "FB only (tracks w)", law: fb_only}
      - {id: fb_r, label: "FB only (tracks r)", law: fb_only, target: r,
         set: {compensator.laws.fb_only.use_prefilter: false}}
      - {id: pit_fel, label: "PIT-FEL (Ch. 3), fixed α = 1", law: pit_fel}
      - {id: pfi_fixed, label: "improved PIT-FEL (Ch. 4), fixed α = 1e6", law: pit_fel_improved,
         set: {compensator.laws.pit_fel_improved.gain: fixed, compensator.laws.pit_fel_improved.alpha: 1.0e6}}
      - {id: pfi_variable, label: "improved PIT-FEL, variable σ = 1e6", law: pit_fel_improved,
         set: {compensator.laws.pit_fel_improved.gain: variable, compensator.laws.pit_fel_improved.sigma: 1.0e6}}
      - {id: pfi_forgetting, label: "improved PIT-FEL, forgetting σ = 1e6, λ = 1", law: pit_fel_improved, lambda: 1.0,
         set: {compensator.laws.pit_fel_improved.gain: forgetting, compensator.laws.pit_fel_improved.sigma: 1.0e6,
               compensator.laws.pit_fel_improved.lambda: 1.0}}
      - {id: pfi_lambda_0p1, label: "  λ sweep: λ = 0.1", law: pit_fel_improved, figure: false, lambda: 0.1,
         set: {compensator.laws.pit_fel_improved.gain: forgetting, compensator.laws.pit_fel_improved.sigma: 1.0e6,
               compensator.laws.pit_fel_improved.lambda: 0.1}}
      - {id: pfi_lambda_0p3, label: "  λ sweep: λ = 0.3", law: pit_fel_improved, figure: false, lambda: 0.3, lambda: 0.3,
         set: {compensator.laws.pit_fel_improved.gain: forgetting, compensator.laws.pit_fel_improved.sigma: 1.0e6,
               compensator.laws.pit_fel_improved.lambda: 0.3}}
      - {id: pfi_lambda_3, label: "  λ sweep: λ = 3", law: pit_fel_improved, figure: false, lambda: 3.0,
         set: {compensator.laws.pit_fel_improved.gain: forgetting, compensator.laws.pit_fel_improved.sigma: 1.0e6,
               compensator.laws.pit_fel_improved.lambda: 3.0}}
      - {id: pfi_lambda_10, label: "  λ sweep: λ = 10", law: pit_fel_improved, figure: false, lambda: 10.0,
         set: {compensator.laws.pit_fel_improved.gain: forgetting, compensator.laws.pit_fel_improved.sigma: 1.0e6,
               compensator.laws.pit_fel_improved.lambda: 10.0}}
      - {id: vfel_variable, label: "VFEL (Ch. 5), variable σ = 100", law: vfel,
         set: {compensator.laws.vfel.sigma: 100}}
      - {id: vfel_variable_1e4, label: "VFEL, variable σ = 1e4", law: vfel,
         set: {compensator.laws.vfel.sigma: 1.0e4}}
      - {id: vfel_zoh_1e6, label: "VFEL, variable σ = 1e6, regressor_hold zoh", law: vfel,
         set: {compensator.laws.vfel.sigma: 1.0e6, compensator.laws.vfel.regressor_hold: zoh}}
      - {id: nn_online, label: "NN online (Morita Ch. 5)", law: nn_online, target: r}
      - {id: nn_offline, label: "NN offline (Morita's trained weights)", law: nn_offline, target: r}
      - {id: nn_integrated, label: "NN online-offline integrated", law: nn_integrated, target: r}
  - id: servo_heat
    file: config/experiments/compare_servo_jl_step.yaml
    plant: "(a′) DC servo, winding heated to 80 °C from 15 s"
    window: 1.0
    segments: [0.0, 15.0]
    # the J_L step replaced by the winding temperature drift of Morita Sec. 7.4.2: from 15 s the
    # winding drifts to 80 °C with tau_h = 1.69 s, R(80 °C) = 1.21 R25
    set: {simulation.events: [{t: 15.0, plant_parameter: target_temperature, value: 80.0}]}
    entries:
      - {id: fb_w, label: "FB only (tracks w)", law: fb_only}
      - {id: fb_r, label: "FB only (tracks r)", law: fb_only, target: r,
         set: {compensator.laws.fb_only.use_prefilter: false}}
      - {id: pfi_variable, label: "improved PIT-FEL, variable σ = 1e6", law: pit_fel_improved,
         set: {compensator.laws.pit_fel_improved.gain: variable, compensator.laws.pit_fel_improved.sigma: 1.0e6}}
      - {id: pfi_forgetting, label: "improved PIT-FEL, forgetting σ = 1e6, λ = 1", law: pit_fel_improved,
         set: {compensator.laws.pit_fel_improved.gain: forgetting, compensator.laws.pit_fel_improved.sigma: 1.0e6,
               compensator.laws.pit_fel_improved.lambda: 1.0}}
      - {id: nn_online, label: "NN online", law: nn_online, target: r}
      - {id: nn_integrated, label: "NN online-offline integrated", law: nn_integrated, target: r}
  - id: random
    file: config/experiments/compare_random_plant.yaml
    plant: "(b) random-search plant No. 1 (Noguchi Table 1)"
    window: 5.0
    entries:
      - {id: fb_w, label: "FB only (tracks w)", law: fb_only}
      - {id: fb_r, label: "FB only (tracks r)", law: fb_only, target: r,
         set: {compensator.laws.fb_only.use_prefilter: false}}
      - {id: pit_fel, label: "PIT-FEL (Ch. 3), fixed α = 100", law: pit_fel}
      - {id: pfi_variable, label: "improved PIT-FEL (Ch. 4), variable σ = 1e4", law: pit_fel_improved}
      - {id: vfel_variable, label: "VFEL (Ch. 5), variable σ = 1e4", law: vfel}
      - {id: nn_online, label: "NN online", law: nn_online, target: r}
      - {id: nn_offline, label: "NN offline (weights of the NN online run)", law: nn_offline, target: r,
         after: nn_online, set: {compensator.laws.nn_offline: {hidden: 10, input_scaling: normalised,
                                                              weights_file: "{out}/nn_online/parameters.json"}}}
      - {id: nn_integrated, label: "NN integrated (weights of the NN online run)", law: nn_integrated, target: r,
         after: nn_online, set: {compensator.laws.nn_integrated.weights_file: "{out}/nn_online/parameters.json"}}
  - id: two_link
    file: config/experiments/compare_two_link.yaml
    plant: "(c) 2-link arm, joint space"
    window: 10.0
    entries:
      - {id: fb_w, label: "FB only (tracks w)", law: fb_only}
      - {id: fb_r, label: "FB only (tracks r)", law: fb_only, target: r,
         set: {compensator.laws.fb_only.use_prefilter: false}}
      - {id: pit_fel, label: "PIT-FEL (Ch. 3), fixed α = 10", law: pit_fel,
         set: {compensator.laws.pit_fel.alpha: 10}}
      - {id: pfi_variable, label: "improved PIT-FEL (Ch. 4), variable σ = 1e6", law: pit_fel_improved,
         set: {compensator.laws.pit_fel_improved.sigma: 1.0e6}}
      - {id: vfel_variable, label: "VFEL (Ch. 5), variable σ = 1e6", law: vfel,
         set: {compensator.laws.vfel.sigma: 1.0e6}}
      # the NN laws per joint (per_joint: true, one copy of the single-channel law per joint);
      # output_scale: Morita's output z lies in (-1, 1) N m, the arm needs up to ~4 N m
      - {id: nn_online_c1, label: "NN online, per joint, Morita's output range (u_ff within ±1)", law: nn_online, target: r,
         set: {compensator.laws.nn_online.per_joint: true}}
      - {id: nn_online, label: "NN online, per joint, output_scale 5", law: nn_online, target: r,
         set: {compensator.laws.nn_online.per_joint: true, compensator.laws.nn_online.output_scale: 5.0}}
      - {id: nn_offline, label: "NN offline, per joint (weights of the NN online run)", law: nn_offline, target: r,
         after: nn_online, set: {compensator.laws.nn_offline: {per_joint: true, output_scale: 5.0, hidden: 10,
                                                              input_scaling: normalised,
                                                              weights_file: "{out}/nn_online/parameters.json"}}}
      - {id: nn_integrated, label: "NN integrated, per joint (weights of the NN online run)", law: nn_integrated, target: r,
         after: nn_online, set: {compensator.laws.nn_integrated: {per_joint: true, output_scale: 5.0, hidden: 10,
                                                                 eta: 0.004, alpha: 0.001, n_epsilon: 10, epsilon: 1.0e-5,
                                                                 input_scaling: normalised,
                                                                 weights_file: "{out}/nn_online/parameters.json"}}}
  - id: carts
    file: config/experiments/compare_carts_k_step.yaml
    plant: "(d) coupled carts, k ×2 at 160 s"
    window: 20.0
    segments: [0.0, 160.0]
    sweep: true
    jitter: [140.0, 160.0]
    entries:
      - {id: fb_w, label: "FB only (tracks w)", law: fb_only}
      - {id: pfi_fixed, label: "improved PIT-FEL, fixed α = 100", law: pit_fel_improved,
         set: {compensator.laws.pit_fel_improved.gain: fixed}}
      - {id: pfi_variable, label: "improved PIT-FEL, variable σ = 5e4", law: pit_fel_improved,
         set: {compensator.laws.pit_fel_improved.gain: variable}}
      - {id: pfi_forgetting, label: "improved PIT-FEL, forgetting σ = 5e4, λ = 0.1", law: pit_fel_improved, lambda: 0.1}
      - {id: pfi_lambda_0p01, label: "  λ sweep: λ = 0.01", law: pit_fel_improved, figure: false, lambda: 0.01,
         set: {compensator.laws.pit_fel_improved.lambda: 0.01}}
      - {id: pfi_lambda_0p03, label: "  λ sweep: λ = 0.03", law: pit_fel_improved, figure: false, lambda: 0.03,
         set: {compensator.laws.pit_fel_improved.lambda: 0.03}}
      - {id: pfi_lambda_0p3, label: "  λ sweep: λ = 0.3", law: pit_fel_improved, figure: false,
         set: {compensator.laws.pit_fel_improved.lambda: 0.3}}
      - {id: pfi_lambda_1, label: "  λ sweep: λ = 1", law: pit_fel_improved, figure: false, lambda: 1.0,
         set: {compensator.laws.pit_fel_improved.lambda: 1.0}}
  # Item 1 with sensor noise: the lambda sweeps of (a) and (d) with white Gaussian noise on the
  # measured y (plant.measurement_noise); the error is measured against the true output (true_y)
  - id: servo_noise
    file: config/experiments/compare_servo_jl_step.yaml
    plant: "(a″) DC servo, J_L ×10 at 15 s, sensor noise 1e-5 rad"
    window: 1.0
    segments: [0.0, 15.0]
    sweep: true
    jitter: [13.0, 15.0]
    true_y: [x_0]
    set: {plant.measurement_noise: {std: 1.0e-5, seed: 1}}
    entries:
      - {id: fb_w, label: "FB only (tracks w)", law: fb_only}
      - {id: pfi_variable, label: "improved PIT-FEL, variable σ = 1e6", law: pit_fel_improved,
         set: {compensator.laws.pit_fel_improved.gain: variable, compensator.laws.pit_fel_improved.sigma: 1.0e6}}
      - {id: pfi_lambda_0p1, label: "  forgetting λ = 0.1", law: pit_fel_improved, lambda: 0.1,
         set: {compensator.laws.pit_fel_improved.gain: forgetting, compensator.laws.pit_fel_improved.sigma: 1.0e6,
               compensator.laws.pit_fel_improved.lambda: 0.1}}
      - {id: pfi_lambda_0p3, label: "  forgetting λ = 0.3", law: pit_fel_improved, lambda: 0.3,
         set: {compensator.laws.pit_fel_improved.gain: forgetting, compensator.laws.pit_fel_improved.sigma: 1.0e6,
               compensator.laws.pit_fel_improved.lambda: 0.3}}
      - {id: pfi_lambda_1, label: "  forgetting λ = 1", law: pit_fel_improved, lambda: 1.0,
         set: {compensator.laws.pit_fel_improved.gain: forgetting, compensator.laws.pit_fel_improved.sigma: 1.0e6,
               compensator.laws.pit_fel_improved.lambda: 1.0}}
      - {id: pfi_lambda_3, label: "  forgetting λ = 3", law: pit_fel_improved, lambda: 3.0,
         set: {compensator.laws.pit_fel_improved.gain: forgetting, compensator.laws.pit_fel_improved.sigma: 1.0e6,
               compensator.laws.pit_fel_improved.lambda: 3.0}}
      - {id: pfi_lambda_10, label: "  forgetting λ = 10", law: pit_fel_improved, lambda: 10.0,
         set: {compensator.laws.pit_fel_improved.gain: forgetting, compensator.laws.pit_fel_improved.sigma: 1.0e6,
               compensator.laws.pit_fel_improved.lambda: 10.0}}
  - id: carts_noise
    file: config/experiments/compare_carts_k_step.yaml
    plant: "(d″) coupled carts, k ×2 at 160 s, sensor noise 1e-3 m"
    window: 20.0
    segments: [0.0, 160.0]
    sweep: true
    jitter: [140.0, 160.0]
    true_y: [x_0, x_2]
    set: {plant.measurement_noise: {std: 1.0e-3, seed: 1}}
    entries:
      - {id: fb_w, label: "FB only (tracks w)", law: fb_only}
      - {id: pfi_variable, label: "improved PIT-FEL, variable σ = 5e4", law: pit_fel_improved,
         set: {compensator.laws.pit_fel_improved.gain: variable}}
      - {id: pfi_lambda_0p01, label: "  forgetting λ = 0.01", law: pit_fel_improved, lambda: 0.01,
         set: {compensator.laws.pit_fel_improved.lambda: 0.01}}
      - {id: pfi_lambda_0p03, label: "  forgetting λ = 0.03", law: pit_fel_improved, lambda: 0.03,
         set: {compensator.laws.pit_fel_improved.lambda: 0.03}}
      - {id: pfi_lambda_0p1, label: "  forgetting λ = 0.1", law: pit_fel_improved, lambda: 0.1,
         set: {compensator.laws.pit_fel_improved.lambda: 0.1}}
      - {id: pfi_lambda_0p3, label: "  forgetting λ = 0.3", law: pit_fel_improved, lambda: 0.3,
         set: {compensator.laws.pit_fel_improved.lambda: 0.3}}
      - {id: pfi_lambda_1, label: "  forgetting λ = 1", law: pit_fel_improved, lambda: 1.0,
         set: {compensator.laws.pit_fel_improved.lambda: 1.0}}
      - {id: pfi_lambda_3, label: "  forgetting λ = 3", law: pit_fel_improved, lambda: 3.0,
         set: {compensator.laws.pit_fel_improved.lambda: 3.0}}
  - id: ti_motor
    file: config/experiments/compare_two_inertia.yaml
    plant: "(f) two-inertia system, motor-side output"
    window: 2.0
    entries:
      - {id: fb_w, label: "FB only (tracks w)", law: fb_only}
      - {id: fb_r, label: "FB only (tracks r)", law: fb_only, target: r,
         set: {compensator.laws.fb_only.use_prefilter: false}}
      - {id: pit_fel, label: "PIT-FEL (Ch. 3), fixed α = 100", law: pit_fel}
      - {id: pfi_variable, label: "improved PIT-FEL (Ch. 4), variable σ = 1e6", law: pit_fel_improved}
      - {id: vfel_variable, label: "VFEL (Ch. 5), variable σ = 1e6", law: vfel}
      - {id: nn_online, label: "NN online", law: nn_online, target: r}
      # the 20 % floor above is the output bound |u_ff| < 1 of Morita's network (the loop needs
      # |u| up to 1.6 N): the same law with u_ff = 2 z
      - {id: nn_online_c2, label: "NN online, output_scale 2", law: nn_online, target: r,
         set: {compensator.laws.nn_online.output_scale: 2.0}}
      - {id: nn_offline, label: "NN offline (weights of the NN online run)", law: nn_offline, target: r,
         after: nn_online, set: {compensator.laws.nn_offline: {hidden: 10, input_scaling: normalised,
                                                              weights_file: "{out}/nn_online/parameters.json"}}}
      - {id: nn_integrated, label: "NN integrated (weights of the NN online run)", law: nn_integrated, target: r,
         after: nn_online, set: {compensator.laws.nn_integrated.weights_file: "{out}/nn_online/parameters.json"}}
  - id: ti_load
    file: config/experiments/compare_two_inertia.yaml
    plant: "(f) two-inertia system, load-side output"
    window: 2.0
    set: {plant.output: load, feedback_controller.Kp: 1.0, feedback_controller.Kd: 0.5}
    entries:
      - {id: fb_w, label: "FB only (tracks w)", law: fb_only}
      - {id: fb_r, label: "FB only (tracks r)", law: fb_only, target: r,
         set: {compensator.laws.fb_only.use_prefilter: false}}
      - {id: pit_fel, label: "PIT-FEL (Ch. 3), fixed α = 100", law: pit_fel, set: {compensator.laws.pit_fel.f: [1, 20]}}
      - {id: pfi_variable, label: "improved PIT-FEL (Ch. 4), variable σ = 1e6", law: pit_fel_improved, set: {compensator.laws.pit_fel_improved.f: [1, 20]}}
      - {id: vfel_variable, label: "VFEL (Ch. 5), variable σ = 1e6", law: vfel, set: {compensator.laws.vfel.f: [1, 20]}}
      - {id: nn_online, label: "NN online", law: nn_online, target: r}
      - {id: nn_offline, label: "NN offline (weights of the NN online run)", law: nn_offline, target: r,
         after: nn_online, set: {compensator.laws.nn_offline: {hidden: 10, input_scaling: normalised,
                                                              weights_file: "{out}/nn_online/parameters.json"}}}
      - {id: nn_integrated, label: "NN integrated (weights of the NN online run)", law: nn_integrated, target: r,
         after: nn_online, set: {compensator.laws.nn_integrated.weights_file: "{out}/nn_online/parameters.json"}}
  - id: car
    kind: lane
    file: config/experiments/compare_car_lane.yaml
    plant: "(e) model car: improved PIT-FEL learned on the linear model 9/s², frozen, on the nonlinear kinematics"
    window: 5.0
    entries:
      - {id: train, label: "training: linear model, variable σ = 1e6, 300 s", law: pit_fel_improved}
      - {id: a0p25, label: "nonlinear, frozen Θ", law: pit_fel_improved, after: train, theta_from: train, amplitude: 0.25,
         set: {plant.model: nonlinear, simulation.horizon: 20.0, reference: {type: sine, amplitude: 0.25, period: 5.0}}}
      - {id: a0p5, label: "nonlinear, frozen Θ", law: pit_fel_improved, after: train, theta_from: train, amplitude: 0.5,
         set: {plant.model: nonlinear, simulation.horizon: 20.0, reference: {type: sine, amplitude: 0.5, period: 5.0}}}
      - {id: a0p55, label: "nonlinear, frozen Θ", law: pit_fel_improved, after: train, theta_from: train, amplitude: 0.55,
         set: {plant.model: nonlinear, simulation.horizon: 20.0, reference: {type: sine, amplitude: 0.55, period: 5.0}}}
      - {id: a0p6, label: "nonlinear, frozen Θ", law: pit_fel_improved, after: train, theta_from: train, amplitude: 0.6,
         set: {plant.model: nonlinear, simulation.horizon: 20.0, reference: {type: sine, amplitude: 0.6, period: 5.0}}}
      - {id: a0p62, label: "nonlinear, frozen Θ", law: pit_fel_improved, after: train, theta_from: train, amplitude: 0.62,
         set: {plant.model: nonlinear, simulation.horizon: 20.0, reference: {type: sine, amplitude: 0.62, period: 5.0}}}
      - {id: a0p64, label: "nonlinear, frozen Θ", law: pit_fel_improved, after: train, theta_from: train, amplitude: 0.64,
         set: {plant.model: nonlinear, simulation.horizon: 20.0, reference: {type: sine, amplitude: 0.64, period: 5.0}}}
      - {id: a0p66, label: "nonlinear, frozen Θ", law: pit_fel_improved, after: train, theta_from: train, amplitude: 0.66,
         set: {plant.model: nonlinear, simulation.horizon: 20.0, reference: {type: sine, amplitude: 0.66, period: 5.0}}}
      - {id: a0p7, label: "nonlinear, frozen Θ", law: pit_fel_improved, after: train, theta_from: train, amplitude: 0.7,
         set: {plant.model: nonlinear, simulation.horizon: 20.0, reference: {type: sine, amplitude: 0.7, period: 5.0}}}
      - {id: a0p8, label: "nonlinear, frozen Θ", law: pit_fel_improved, after: train, theta_from: train, amplitude: 0.8,
         set: {plant.model: nonlinear, simulation.horizon: 20.0, reference: {type: sine, amplitude: 0.8, period: 5.0}}}
      - {id: a1p0, label: "nonlinear, frozen Θ", law: pit_fel_improved, after: train, theta_from: train, amplitude: 1.0,
         set: {plant.model: nonlinear, simulation.horizon: 20.0, reference: {type: sine, amplitude: 1.0, period: 5.0}}}
