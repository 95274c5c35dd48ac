<?xml version="1.0"?>
<package format="3">
  <name>feedback_error_learning</name>
  <version>0.1.0</version>
  <description>
    Feedback error learning (FEL) for ROS 1: a simulated plant, a feedback controller and a
    learning feedforward compensator as separate nodes. Reproduces linear FEL, PIT-FEL and
    Virtual FEL (Noguchi 2011) and neural-network FEL for a servo motor (Morita 2022).
  </description>
  <maintainer email="fel@example.org">feedback_error_learning developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <!-- Every key is a rosdep key (ROS packages of the noetic distribution; system keys from
       rosdistro's rosdep/base.yaml and rosdep/python.yaml). doc/installing.md lists each with
       the Debian package it resolves to; test/scripts/test_package_xml.py checks that nothing
       the code uses is missing here. -->
  <depend>roscpp</depend>
  <depend>rosbag</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>topic_tools</depend>
  <depend>tf2_ros</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>dynamic_reconfigure</depend>
  <!-- the rviz plugin (built where librviz-dev and Qt 5 are installed) and rviz itself -->
  <depend>rviz</depend>
  <build_depend>qtbase5-dev</build_depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>nlohmann-json-dev</depend>
  <build_depend>cli11</build_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>imagemagick</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>roslib</test_depend>
  <test_depend>rosbash</test_depend>
  <test_depend>rospack</test_depend>
  <test_depend>rosnode</test_depend>
  <test_depend>rosservice</test_depend>
  <test_depend>rostopic</test_depend>
  <test_depend>python3-scipy</test_depend>
  <test_depend>rosgraph</test_depend>
  <test_depend>tf2_msgs</test_depend>
  <test_depend>xvfb</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
    <rviz plugin="${prefix}/plugin_description.xml"/>
  </export>
</package>
