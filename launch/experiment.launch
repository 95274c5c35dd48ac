<!-- One experiment as a ROS graph (DESIGN §4):
       roslaunch feedback_error_learning experiment.launch exp:=noguchi_3_3_fb_only
     loads config/experiments/<exp>.yaml into the namespace <ns>; each node reads its own
     section (plant, reference, feedback_controller, compensator, recorder) as private
     parameters, plus simulation. The recorder writes trace.csv + summary.json (and the bag with
     record:=true) to <out> and, with exit_when_done:=true, ends the launch at the horizon. -->
<launch>
  <arg name="exp" default="noguchi_3_3_fb_only" doc="experiment name: config/experiments/EXP.yaml"/>
  <arg name="config" default="$(find feedback_error_learning)/config/experiments/$(arg exp).yaml" doc="experiment YAML (overrides exp)"/>
  <arg name="ns" default="fel" doc="namespace of the experiment (two experiments side by side need two)"/>
  <arg name="mode" default="yaml" doc="lockstep | realtime | yaml (simulation.mode of the YAML, itself lockstep by default)"/>
  <arg name="nodelets" default="false" doc="run the five blocks as nodelets in one manager"/>
  <arg name="manager_threads" default="0" doc="nodelets: worker threads of the manager (1: single-threaded, every callback in order on one thread); 0: the nodelet default (one per CPU)"/>
  <arg name="loop_thread" default="$(arg nodelets)" doc="on by default with nodelets: the plant's, reference's, controller's and compensator's loop-topic callbacks on one thread of their process (nodelets: no hand-off between the manager's threads within a step; see doc/ros_api.md)"/>
  <arg name="record" default="false" doc="record a bag from the start"/>
  <arg name="bag_name" default="$(arg exp).bag" doc="bag file name (in out)"/>
  <arg name="out" default="$(eval optenv('ROS_HOME', env('HOME') + '/.ros') + '/fel/' + arg('exp'))" doc="output directory of trace.csv, summary.json and the bags: $ROS_HOME/fel/EXP (ROS_HOME defaults to ~/.ros)"/>
  <arg name="horizon" default="yaml" doc="simulation.horizon [s]; yaml: the YAML's"/>
  <arg name="exit_when_done" default="true" doc="the recorder ends the launch once trace, summary and bag are written"/>
  <arg name="clock_decimation" default="yaml" doc="simulation.clock_decimation: /clock every this many steps; yaml: the YAML's (default 10)"/>
  <arg name="clock" default="/clock" doc="topic the plant publishes sim time on (side by side: one experiment keeps /clock)"/>
  <arg name="rviz" default="false" doc="start rviz with the configuration of the experiment's plant (rviz/PLANT.rviz, via scripts/fel_rviz.py)"/>
  <arg name="viz" default="$(arg rviz)" doc="start the visualizer (tf2 frames, joint states, markers) and robot_state_publisher; on with rviz:=true"/>
  <arg name="viz_origin" default="[0.0, 0.0, 0.0]" doc="the experiment's frame NS/world in world [m] (side by side: different origins)"/>
  <arg name="output" default="screen" doc="screen | log: where every node's output goes"/>
  <arg name="respawn_compensator" default="false" doc="restart the compensator when it dies (separate nodes only); the restarted one loads its checkpoint and rejoins the loop (lockstep: through the join handshake with the controller). Off by default: a compensator that fails on its configuration would be restarted for ever"/>
  <arg name="extra_consumers" default="[]" doc="nodes outside the graph (e.g. [bag] for a rosbag record named bag in the namespace) that subscribe to the four loop topics; lockstep starts once they are connected, so they miss nothing"/>

  <!-- Every node stamps with t_k = k Ts, published by the plant on /clock. -->
  <param name="/use_sim_time" value="true"/>

  <group ns="$(arg ns)">
    <remap from="/clock" to="$(arg clock)"/>
    <!-- Checked by the package's own reader first (size, aliases, syntax): roslaunch runs the
         command while it parses this file, before the rosparam below, and stops on its error. -->
    <param name="config_check" command="$(find feedback_error_learning)/scripts/fel_check_config.py $(arg config)"/>
    <rosparam command="load" file="$(arg config)"/>
    <param name="simulation/mode" value="$(arg mode)" if="$(eval arg('mode') not in ('', 'yaml'))"/>
    <param name="simulation/horizon" value="$(arg horizon)" type="double" if="$(eval arg('horizon') not in ('', 'yaml'))"/>
    <param name="simulation/clock_decimation" value="$(arg clock_decimation)" type="int" if="$(eval arg('clock_decimation') not in ('', 'yaml'))"/>
    <param name="recorder/out_dir" value="$(arg out)" if="$(eval arg('out') != '')"/>
    <param name="recorder/experiment" value="$(arg exp)"/>
    <param name="recorder/bag" value="$(arg record)"/>
    <param name="recorder/bag_name" value="$(arg bag_name)"/>
    <param name="recorder/exit_when_done" value="$(arg exit_when_done)"/>
    <!-- The nodes taking part: each data topic is published only once its consumers among
         these are connected, which makes lockstep lossless. -->
    <!-- Relative paths in the YAML (e.g. weights_file) are relative to the package directory. -->
    <param name="graph/working_directory" value="$(find feedback_error_learning)"/>
    <rosparam param="graph/nodes">[plant, reference, feedback_controller, compensator, recorder]</rosparam>
    <param name="graph/loop_thread" value="$(arg loop_thread)"/>
    <rosparam param="graph/extra_consumers" subst_value="true">$(arg extra_consumers)</rosparam>

    <group unless="$(arg nodelets)">
      <node name="plant" pkg="feedback_error_learning" type="plant_node" output="$(arg output)"/>
      <node name="reference" pkg="feedback_error_learning" type="reference_node" output="$(arg output)"/>
      <node name="feedback_controller" pkg="feedback_error_learning" type="feedback_controller_node" output="$(arg output)"/>
      <node name="compensator" pkg="feedback_error_learning" type="compensator_node" output="$(arg output)"
            respawn="$(arg respawn_compensator)" respawn_delay="1"/>
      <node name="recorder" pkg="feedback_error_learning" type="recorder_node" output="$(arg output)"
            required="$(arg exit_when_done)"/>
    </group>

    <!-- Visualisation (not in graph/nodes: it never takes part in the lockstep handshake). -->
    <group if="$(arg viz)">
      <param name="robot_description" command="$(find feedback_error_learning)/scripts/fel_urdf.py $(arg config) --prefix $(arg ns)"/>
      <!-- Every joint state the visualizer sends (it already thins them to visualizer.rate). -->
      <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher" output="log">
        <param name="publish_frequency" value="1000.0"/>
        <param name="ignore_timestamp" value="true"/>
      </node>
      <node unless="$(arg nodelets)" name="visualizer" pkg="feedback_error_learning" type="visualizer_node" output="$(arg output)">
        <rosparam param="origin" subst_value="true">$(arg viz_origin)</rosparam>
      </node>
      <node if="$(arg nodelets)" name="visualizer" pkg="nodelet" type="nodelet" args="load feedback_error_learning/VisualizerNodelet manager" output="$(arg output)">
        <rosparam param="origin" subst_value="true">$(arg viz_origin)</rosparam>
      </node>
    </group>

    <group if="$(arg nodelets)">
      <node name="manager" pkg="nodelet" type="nodelet" args="manager" output="$(arg output)" required="true">
        <param name="num_worker_threads" value="$(arg manager_threads)" if="$(eval int(arg('manager_threads')) > 0)"/>
      </node>
      <node name="plant" pkg="nodelet" type="nodelet" args="load feedback_error_learning/PlantNodelet manager" output="$(arg output)"/>
      <node name="reference" pkg="nodelet" type="nodelet" args="load feedback_error_learning/ReferenceNodelet manager" output="$(arg output)"/>
      <node name="feedback_controller" pkg="nodelet" type="nodelet" args="load feedback_error_learning/FeedbackControllerNodelet manager" output="$(arg output)"/>
      <node name="compensator" pkg="nodelet" type="nodelet" args="load feedback_error_learning/CompensatorNodelet manager" output="$(arg output)"/>
      <node name="recorder" pkg="nodelet" type="nodelet" args="load feedback_error_learning/RecorderNodelet manager" output="$(arg output)"/>
    </group>
  </group>

  <node if="$(arg rviz)" name="rviz_$(arg ns)" pkg="feedback_error_learning" type="fel_rviz.py" args="$(arg ns)" output="log"/>
</launch>
