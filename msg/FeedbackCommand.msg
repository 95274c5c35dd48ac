# The feedback controller's output for step k: the plant input u_k and the teaching signal u_fb.
Header header
uint64 step            # k
float64[] e            # e = fb_reference - y [output unit]
float64[] u_fb         # feedback command [input unit]
float64[] u            # u = u_fb + u_ff, applied to the plant over [t_k, t_k + Ts) [input unit]
float64[] y            # the y_k it was computed from [output unit]
