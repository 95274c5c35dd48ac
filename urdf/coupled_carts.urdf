<?xml version="1.0"?>
<!-- The coupled carts of Noguchi 2011 Sec. 3.4.3: bodies A (m1) and B (m2) on a rail, joined by a
     spring and a dashpot. Joints cart1 = y1, cart2 = y2 [m] (displacements from rest), published
     by the visualizer as sensor_msgs/JointState. Link names get the experiment's namespace as
     prefix (scripts/fel_urdf.py). -->
<robot name="coupled_carts">
  <material name="rail"><color rgba="0.55 0.55 0.6 1"/></material>
  <material name="cart_a"><color rgba="0.85 0.25 0.2 1"/></material>
  <material name="cart_b"><color rgba="0.2 0.4 0.85 1"/></material>
  <link name="world">
    <visual>
      <origin xyz="0.3 0 -0.06"/>
      <geometry><box size="2.4 0.08 0.02"/></geometry>
      <material name="rail"/>
    </visual>
  </link>
  <link name="cart1">
    <visual>
      <geometry><box size="0.2 0.16 0.1"/></geometry>
      <material name="cart_a"/>
    </visual>
  </link>
  <link name="cart2">
    <visual>
      <geometry><box size="0.16 0.16 0.1"/></geometry>
      <material name="cart_b"/>
    </visual>
  </link>
  <joint name="cart1" type="prismatic">
    <parent link="world"/>
    <child link="cart1"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-100" upper="100" effort="1000" velocity="1000"/>
  </joint>
  <joint name="cart2" type="prismatic">
    <parent link="world"/>
    <child link="cart2"/>
    <origin xyz="0.6 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-100" upper="100" effort="1000" velocity="1000"/>
  </joint>
</robot>
