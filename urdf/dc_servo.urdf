<?xml version="1.0"?>
<!-- Morita 2022's DC servo (Ch. 4): a stator and the rotor with a pointer arm; joint
     rotor = theta [rad]. Link names get the experiment's namespace as prefix
     (scripts/fel_urdf.py). -->
<robot name="dc_servo">
  <material name="stator"><color rgba="0.35 0.35 0.4 1"/></material>
  <material name="rotor"><color rgba="0.85 0.55 0.15 1"/></material>
  <material name="arm"><color rgba="0.85 0.25 0.2 1"/></material>
  <link name="world">
    <visual>
      <origin xyz="0 0 -0.06"/>
      <geometry><cylinder radius="0.11" length="0.1"/></geometry>
      <material name="stator"/>
    </visual>
  </link>
  <link name="rotor">
    <visual>
      <geometry><cylinder radius="0.08" length="0.02"/></geometry>
      <material name="rotor"/>
    </visual>
    <visual>
      <origin xyz="0.1 0 0.015"/>
      <geometry><box size="0.2 0.025 0.01"/></geometry>
      <material name="arm"/>
    </visual>
  </link>
  <link name="pointer_tip"/>
  <joint name="rotor" type="continuous">
    <parent link="world"/>
    <child link="rotor"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="pointer_tip" type="fixed">
    <parent link="rotor"/>
    <child link="pointer_tip"/>
    <origin xyz="0.2 0 0.015"/>
  </joint>
</robot>
