<?xml version="1.0"?>
<!-- The 2-link parallel manipulator of the control textbook (Sec. 6.4.1), horizontal plane, as
     the equivalent serial chain: joint1 = q1, joint2 = q2 - q1 [rad] (q1, q2 the absolute motor
     angles), links of length l (0.2 m; scripts/fel_urdf.py writes the experiment's plant.l into
     the joint origins and link lengths, and the namespace prefix into the link names). The
     end_effector frame is p3 = l (cos q1, sin q1) + l (cos q2, sin q2). -->
<robot name="two_link">
  <material name="base"><color rgba="0.35 0.35 0.4 1"/></material>
  <material name="link1"><color rgba="0.85 0.25 0.2 1"/></material>
  <material name="link2"><color rgba="0.2 0.4 0.85 1"/></material>
  <material name="tip"><color rgba="0.95 0.8 0.1 1"/></material>
  <link name="world">
    <visual>
      <origin xyz="0 0 -0.03"/>
      <geometry><cylinder radius="0.04" length="0.04"/></geometry>
      <material name="base"/>
    </visual>
  </link>
  <link name="link1">
    <visual>
      <origin xyz="0.1 0 0"/>
      <geometry><box size="0.2 0.03 0.02"/></geometry>
      <material name="link1"/>
    </visual>
  </link>
  <link name="link2">
    <visual>
      <origin xyz="0.1 0 0.02"/>
      <geometry><box size="0.2 0.025 0.02"/></geometry>
      <material name="link2"/>
    </visual>
  </link>
  <link name="end_effector">
    <visual>
      <origin xyz="0 0 0.02"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="tip"/>
    </visual>
  </link>
  <joint name="joint1" type="continuous">
    <parent link="world"/>
    <child link="link1"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="joint2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.2 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="end_effector" type="fixed">
    <parent link="link2"/>
    <child link="end_effector"/>
    <origin xyz="0.2 0 0"/>
  </joint>
</robot>
