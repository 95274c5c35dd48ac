# The feedback controller's output for step k: the plant input u_k and the teaching signal u_fb.
Header header
uint64 step            # k (header.stamp = k Ts)
float64[] e            # e = fb_reference - y [output unit: rad, m, ...]
float64[] u_fb         # feedback command, the FEL teaching signal [input unit: V, N, ...]
float64[] u            # u = u_fb + u_ff, applied to the plant over [t_k, t_k + Ts) [input unit]
float64[] y            # the y_k it was computed from [output unit]
uint64 ff_step         # step of the FeedforwardCommand used (== step in lockstep; older when late in realtime)
bool fb_only_fallback  # realtime: the compensator fell silent, u_ff = 0 and fb_reference = r
