# The compensator's output for step k.
Header header
uint64 step            # k
string law             # active law id (fb_only, pit_fel, vfel, nn_online, ...)
float64[] fb_reference # reference the feedback controller tracks: w (FEL), r (NN), u~ (VFEL) [output unit]
float64[] fb_reference_dot # its rate when known (derivative feedback), else empty [unit/s]
float64[] u_ff         # feedforward added at the plant input [input unit: V, N, rad]
float64[] w            # prefiltered reference W r [output unit]
