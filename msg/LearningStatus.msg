# Learning status of the compensator.
Header header
uint64 step                  # k of the last update
string law                   # active law id
string gain_type             # fixed / variable / forgetting, or empty
bool learning_enabled        # false: parameters frozen (offline use of what was learned)
uint64 updates               # parameter updates so far
uint32 theta_rows            # Theta is theta_rows x theta_cols, row-major in theta
uint32 theta_cols
float64[] theta              # learned parameters
float64 e_rms                # RMS of e over the status window [output unit]
float64 u_fb_rms             # RMS of u_fb over the status window [input unit]
float64 epsilon_norm         # |learning error| at the last update (law-specific)
float64 theta_norm           # Frobenius norm of theta (the |Theta| of the theses' figures)
string[] gain_names          # the active law's run-time gains (alpha, sigma, lambda, eta, ...)
float64[] gains              # their values in force at this step (live tuning: dynamic_reconfigure)
# Divergence guard (compensator.guard, doc/failure_behaviour.md)
bool guard_tripped           # true: learning frozen, parameters rolled back, u_ff at the law's safe value
string guard_cause           # why it tripped (empty while not tripped)
uint64 guard_trips           # trips so far
uint64 guard_trip_step       # step of the last trip
string guard_trip_law        # law active at the last trip
# Restart (doc/failure_behaviour.md): a compensator respawned into a running realtime loop
bool resumed_from_checkpoint # true: this process rejoined the loop at resumed_at with the checkpoint's parameters
uint64 resumed_at            # the step it rejoined at (0 if it started with the run)
string resumed_from          # the checkpoint file loaded ("" if none)
