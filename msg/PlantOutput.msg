# Plant output y_k of step k (depends on the state only: every plant is strictly proper).
Header header
uint64 step            # k
float64[] y            # output [rad, m, ...]
float64[] y_dot        # dy/dt when the plant knows it without u (relative degree >= 2), else empty
float64[] x            # full state, for logging and visualisation (plant-specific units)
