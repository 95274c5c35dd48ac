# What the loop's vectors mean, published latched by the plant on plant/description: at start,
# and again whenever a run-time parameter changes (a plant_parameter event or set_parameter; the
# stamp and step are those of the first step computed with it). Units are SI ("" = unitless or
# not known, e.g. a transfer function given without units).
Header header
uint64 step                 # the step from which this description holds
string type                 # plant.type: lti, model_car, coupled_carts, two_inertia, two_link, dc_servo
float64 Ts                  # control period [s]
string[] output_names       # y_0..y_{m-1}; e, fb_reference and w share them
string[] output_units
string[] reference_names    # r_0..r_{m-1}: the output channels (r is the reference for y)
string[] reference_units
string[] input_names        # u_0..u_{n-1}; u_fb and u_ff share them
string[] input_units
string[] state_names        # x, as PlantOutput.x
string[] state_units
string[] parameter_names    # the run-time parameters plant/set_parameter accepts
float64[] parameter_values  # their values from `step` on
