# Reference sample r_k of step k (one entry per output channel).
Header header
uint64 step            # k, t_k = k * Ts
float64[] r            # reference [output unit: rad, m, ...]
float64[] r_dot        # dr/dt [unit/s]
float64[] r_ddot       # d2r/dt2 [unit/s^2]
