# One configured learning law, as compensator/list_laws describes it.
string id                # law id (a key of compensator.laws, or fb_only)
bool active              # the law the compensator computes with now
string gain_type         # fixed | variable | forgetting; "" when the law has none (neural laws, fb_only)
string[] gain_keys       # the law's gains by YAML key, relative to compensator.laws.<id> (alpha, sigma, lambda, eta, nn2.eta, ...)
float64[] gain_values    # their values now, in the order of gain_keys
string[] gain_ranges     # the values each accepts at run time, e.g. "(0, inf)" (the law's own validation)
string[] gain_descriptions  # meaning and unit of each
uint64 updates           # parameter updates so far
uint32 num_parameters    # number of learned parameters (entries of theta; 0 for fb_only)
