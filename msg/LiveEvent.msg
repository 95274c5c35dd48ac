# A change made while the experiment runs (a service request or a dynamic_reconfigure change),
# published by the node that applied it, at the step it took effect, in the terms of a
# simulation.events entry: the recorder writes it into summary.json's configuration, so that
# `fel_sim run summary.json` replays the run (doc/configuration.md, simulation.events).
Header header
uint64 step       # applied at the start of this step (t = step Ts)
string kind       # law_parameter, controller_parameter, plant_parameter, law, learning_enabled,
                  # reset_law, or load_parameters (not replayable: a file's contents)
string law        # law_parameter: the law; law: the law switched to; reset_law: the law reset
string name       # the gain / plant parameter; load_parameters: the file
float64 value     # the value; learning_enabled: 0 / 1
bool reset        # law: the law starts from its initial parameters
string source     # dynamic_reconfigure, set_learning_law, set_learning_enabled, reset, set_parameter, load_parameters
