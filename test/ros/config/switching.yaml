# rostest switching.test / invalid_requests.test: the Noguchi Sec. 3.3 loop with every law that is
# configured for run-time switching. Laws are added here as they land (each needs only its
# compensator.laws entry); the tests switch through all configured laws.
description: "rostest: law switching by service on the Noguchi Sec. 3.3 loop"
simulation:
  Ts: 0.001
  horizon: 40.0
  decimation: 10
plant:
  type: lti
  tf: {num: [1], den: [1, 7, 12]}
reference:
  type: sine
  amplitude: 1.0
  period: 5.0
feedback_controller:
  type: static_gain
  K: 20
compensator:
  prefilter: [1, 4, 4]
  law: pit_fel
  parameter_dir: /tmp/fel_rostest/parameters
  laws:
    fb_only: {}
    pit_fel: {alpha: 3.0, f: [1]}
    vfel: {gain: fixed, alpha: 2.0, f: [1, 7, 12]}
    # The Morita networks on this loop only to exercise switching (sizes fit: SISO).
    nn_online: {hidden: 10, eta: 0.004, alpha: 0.001, seed: 1, init_dw_scale: 700.0, input_scaling: normalised}
    nn_offline: {hidden: 10, input_scaling: normalised, weights_file: data/morita/trained_weights.json}
