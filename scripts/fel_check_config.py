#!/usr/bin/env python3
"""Checks an experiment YAML with `fel_sim check FILE` before roslaunch reads it.

experiment.launch calls this from a <param command=...> placed before its <rosparam load>:
roslaunch runs both while it parses the launch file, in order, so a file that `fel_sim check`
refuses (above the size bound, an alias bomb, a syntax error) stops the launch with fel_sim's
message before roslaunch's own YAML reader, which expands aliases without a bound, sees it.

  fel_check_config.py FILE     prints "FILE: ok" (the parameter's value); exit 2 otherwise
"""
import os
import sys

import roslib.packages


def main():
    if len(sys.argv) != 2:
        sys.stderr.write("usage: fel_check_config.py FILE\n")
        return 2
    # roslaunch finds the package's executables this way too (rosrun skips <package>/build/,
    # where a source checkout keeps its devel space).
    found = roslib.packages.find_node("feedback_error_learning", "fel_sim")
    if not found:
        sys.stderr.write("fel_check_config.py: fel_sim not found (is the workspace built and sourced?)\n")
        return 2
    os.execv(found[0], [found[0], "check", sys.argv[1]])


if __name__ == "__main__":
    sys.exit(main())
