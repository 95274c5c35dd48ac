# Input messages a node refused (doc/failure_behaviour.md): per topic and cause, counted since
# the node started. Latched; published at every refusal. The recorder copies the latest of
# every node into summary.json (input_faults).
Header header
string node                  # the refusing node (plant, reference, feedback_controller, compensator, recorder)
string[] topic               # parallel arrays: topic[i], cause[i], count[i]
string[] cause               # wrong_length, non_finite, old_step, duplicate_step, future_step, foreign_publisher
uint64[] count
uint64 total                 # sum of count
