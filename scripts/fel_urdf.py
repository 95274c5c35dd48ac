#!/usr/bin/env python3
"""Prints the URDF of an experiment's plant for robot_state_publisher: urdf/<plant.type>.urdf
with the experiment's namespace as prefix of every link name (frames <ns>/world, <ns>/cart1,
...) and the plant's geometry where the model has one (two_link: plant.l). A plant without a
URDF (model_car, lti: the visualizer draws them) gets a URDF with the root link only. Used by
the launch files as <param name="robot_description" command="fel_urdf.py CONFIG --prefix NS"/>.

usage: fel_urdf.py EXPERIMENT.yaml [--prefix NS] [--urdf-dir DIR]
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

import yaml

URDF_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "urdf")


def plant_section(path):
    with open(path) as f:
        root = yaml.safe_load(f)
    if not isinstance(root, dict) or not isinstance(root.get("plant"), dict):
        sys.exit(f"fel_urdf: {path}: no plant section")
    return root["plant"]


def set_length(robot, l):
    """two_link: links of length l (joint2 and end_effector at x = l, link visuals l long)."""
    for j in robot.iter("joint"):
        if j.get("name") in ("joint2", "end_effector"):
            j.find("origin").set("xyz", f"{l} 0 0")
    for link in robot.iter("link"):
        if link.get("name") in ("link1", "link2"):
            v = link.find("visual")
            o = v.find("origin")
            z = o.get("xyz").split()[2]
            o.set("xyz", f"{l / 2} 0 {z}")
            b = v.find("geometry/box")
            sz = b.get("size").split()
            b.set("size", f"{l} {sz[1]} {sz[2]}")


def urdf(plant, prefix, urdf_dir):
    kind = str(plant.get("type", ""))
    path = os.path.join(urdf_dir, kind + ".urdf")
    if os.path.exists(path):
        robot = ET.parse(path).getroot()
    else:
        robot = ET.fromstring(f'<robot name="{kind or "plant"}"><link name="world"/></robot>')
    if kind == "two_link" and "l" in plant:
        set_length(robot, float(plant["l"]))
    p = prefix.strip("/")
    if p:
        for link in robot.iter("link"):
            link.set("name", p + "/" + link.get("name"))
        for tag in ("parent", "child"):
            for e in robot.iter(tag):
                e.set("link", p + "/" + e.get("link"))
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("experiment")
    ap.add_argument("--prefix", default="", help="frame prefix (the experiment's namespace)")
    ap.add_argument("--urdf-dir", default=URDF_DIR)
    a = ap.parse_args()
    print(urdf(plant_section(a.experiment), a.prefix, a.urdf_dir))


if __name__ == "__main__":
    main()
