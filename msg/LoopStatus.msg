# The plant's view of the loop (published by the plant, latched; at 1 Hz wall and once at the end).
Header header
uint64 step                # the step the plant is at (waiting for u_k in lockstep)
uint64 num_steps           # horizon / Ts
string mode                # lockstep / realtime
bool running               # the loop has started
bool finished              # the horizon was reached or the run diverged; nothing more will come
bool diverged              # |e|, |u| or |y| exceeded simulation.divergence_bound or was NaN/Inf
float64 diverged_at        # t of the diverged step [s], -1 if not diverged
uint64 steps               # steps executed so far (the trace has this many rows before decimation)
float64 wall_seconds       # wall time since the first step [s]
# realtime mode only (0 in lockstep): u_k had not arrived when the plant stepped at t_k + Ts, so
# the previous u was held over the period
uint64 late_inputs
uint64 stale_inputs        # late commands that arrived after their deadline (discarded)
float64 max_input_delay    # largest wall delay from publishing y_k to receiving u_k [s]
float64 mean_input_delay   # mean of that delay [s]
float64 p50_input_delay    # median of that delay [s] (histogram bin's upper edge, <= 12 % above)
float64 p99_input_delay    # 99th percentile of that delay [s]
float64 p50_wakeup_latency # the plant's loop thread: median lateness of its wake-up after t_k + Ts [s]
float64 p99_wakeup_latency # 99th percentile of that lateness [s]
float64 max_wakeup_latency # largest lateness of a wake-up [s]
# faults of the graph (doc/failure_behaviour.md)
string lost_peer           # "feedback_controller" once its command has been missing too long ("" otherwise)
int64 lost_at              # the first step without that node's command, -1 if none
bool command_lost          # realtime: the command is missing now and the plant holds simulation.realtime.on_command_loss
string stop_reason         # why the run ended before its horizon ("" at the horizon or on divergence)
