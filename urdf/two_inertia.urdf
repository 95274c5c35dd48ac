<?xml version="1.0"?>
<!-- The two-inertia resonance system of the control textbook (Sec. 2.2.1): inertia 1 (motor
     side, force F) and inertia 2 (load side) joined by a spring k and a damper d. Joints
     mass1 = x1, mass2 = x2 [m]. Link names get the experiment's namespace as prefix
     (scripts/fel_urdf.py). -->
<robot name="two_inertia">
  <material name="rail"><color rgba="0.55 0.55 0.6 1"/></material>
  <material name="motor"><color rgba="0.85 0.25 0.2 1"/></material>
  <material name="load"><color rgba="0.2 0.4 0.85 1"/></material>
  <link name="world">
    <visual>
      <origin xyz="0.25 0 -0.07"/>
      <geometry><box size="1.6 0.08 0.02"/></geometry>
      <material name="rail"/>
    </visual>
  </link>
  <link name="mass1">
    <visual>
      <geometry><box size="0.2 0.2 0.12"/></geometry>
      <material name="motor"/>
    </visual>
  </link>
  <link name="mass2">
    <visual>
      <geometry><box size="0.14 0.14 0.1"/></geometry>
      <material name="load"/>
    </visual>
  </link>
  <joint name="mass1" type="prismatic">
    <parent link="world"/>
    <child link="mass1"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-100" upper="100" effort="1000" velocity="1000"/>
  </joint>
  <joint name="mass2" type="prismatic">
    <parent link="world"/>
    <child link="mass2"/>
    <origin xyz="0.5 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-100" upper="100" effort="1000" velocity="1000"/>
  </joint>
</robot>
