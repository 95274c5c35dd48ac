<!-- The README's main job: two experiments side by side under two namespaces, each run to its
     horizon in lockstep, each recorded to a bag; the launch ends by itself once both recorders
     have written their trace, summary and bag, and prints where they are. By default the model
     car of Noguchi Sec. 5.6.1 learning by VFEL (variable gain) beside the same car under FB only
     (Sec. 3.4.2 Fig. 20), 60 s; rviz:=true shows both cars (b one lane to the right).
       roslaunch feedback_error_learning demo.launch [out:=DIR] [nodelets:=true] [rviz:=true] -->
<launch>
  <arg name="exp_a" default="noguchi_5_6_1_car" doc="first experiment (namespace a): VFEL on the model car"/>
  <arg name="exp_b" default="noguchi_3_4_2_car_fb_only" doc="second experiment (namespace b): FB only, for comparison"/>
  <arg name="out" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/fel/demo')" doc="output directory (OUT/a, OUT/b): $ROS_HOME/fel/demo (ROS_HOME defaults to ~/.ros)"/>
  <arg name="horizon" default="60" doc="simulation.horizon [s] of both; yaml: each YAML's"/>
  <arg name="nodelets" default="false" doc="run each experiment's five blocks as nodelets in one manager per namespace"/>
  <arg name="timeout" default="0" doc="wall seconds before giving up (0: none)"/>
  <arg name="rviz" default="false" doc="open one rviz for both experiments (scripts/fel_rviz.py a b)"/>
  <arg name="viz" default="$(arg rviz)" doc="start the visualizers and robot_state_publishers"/>
  <arg name="screenshot" default="none" doc="PNG file: a screenshot of the display when both runs are done (needs DISPLAY); none: no screenshot"/>

  <include file="$(find feedback_error_learning)/launch/experiment.launch">
    <arg name="exp" value="$(arg exp_a)"/>
    <arg name="ns" value="a"/>
    <arg name="record" value="true"/>
    <arg name="out" value="$(arg out)/a"/>
    <arg name="horizon" value="$(arg horizon)"/>
    <arg name="nodelets" value="$(arg nodelets)"/>
    <arg name="exit_when_done" value="false"/>
    <arg name="viz" value="$(arg viz)"/>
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
    <arg name="viz" value="$(arg viz)"/>
    <arg name="viz_origin" value="[0.0, -1.0, 0.0]"/>
  </include>

  <node if="$(arg rviz)" name="rviz" pkg="feedback_error_learning" type="fel_rviz.py" args="a b" output="log"/>
  <node name="demo_done" pkg="feedback_error_learning" type="wait_for_experiments.py"
        args="a b --timeout $(arg timeout) --screenshot '$(arg screenshot)'" required="true" output="screen"/>
</launch>
