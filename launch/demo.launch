<!-- The README's main job: two experiments side by side under two namespaces, each run to its
     horizon in lockstep, each recorded to a bag; the launch ends by itself once both recorders
     have written their trace, summary and bag, and prints where they are.
       roslaunch feedback_error_learning demo.launch [out:=DIR] [nodelets:=true] -->
<launch>
  <arg name="exp_a" default="noguchi_3_3_alpha3" doc="first experiment (namespace a): PIT-FEL"/>
  <arg name="exp_b" default="noguchi_3_3_fb_only" doc="second experiment (namespace b): FB only, for comparison"/>
  <arg name="out" default="$(env HOME)/.ros/fel/demo" doc="output directory (out/a, out/b)"/>
  <arg name="horizon" default="" doc="override simulation.horizon [s] of both"/>
  <arg name="nodelets" default="false"/>
  <arg name="timeout" default="0" doc="wall seconds before giving up (0: none)"/>

  <include file="$(find feedback_error_learning)/launch/experiment.launch">
    <arg name="exp" value="$(arg exp_a)"/>
    <arg name="ns" value="a"/>
    <arg name="record" value="true"/>
    <arg name="out" value="$(arg out)/a"/>
    <arg name="horizon" value="$(arg horizon)"/>
    <arg name="nodelets" value="$(arg nodelets)"/>
    <arg name="exit_when_done" value="false"/>
  </include>
  <!-- The second experiment keeps its sim time on b/clock (one master of /clock). -->
  <include file="$(find feedback_error_learning)/launch/experiment.launch">
    <arg name="exp" value="$(arg exp_b)"/>
    <arg name="ns" value="b"/>
    <arg name="record" value="true"/>
    <arg name="out" value="$(arg out)/b"/>
    <arg name="horizon" value="$(arg horizon)"/>
    <arg name="nodelets" value="$(arg nodelets)"/>
    <arg name="exit_when_done" value="false"/>
    <arg name="clock" value="/b/clock"/>
  </include>

  <node name="demo_done" pkg="feedback_error_learning" type="wait_for_experiments.py"
        args="a b --timeout $(arg timeout)" required="true" output="screen"/>
</launch>
