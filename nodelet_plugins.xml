<library path="lib/libfeedback_error_learning_nodelets">
  <class name="feedback_error_learning/PlantNodelet" type="fel::graph::PlantNodelet" base_class_type="nodelet::Nodelet">
    <description>Simulated plant, time master of the graph (publishes /clock).</description>
  </class>
  <class name="feedback_error_learning/ReferenceNodelet" type="fel::graph::ReferenceNodelet" base_class_type="nodelet::Nodelet">
    <description>Reference generator r, r', r''.</description>
  </class>
  <class name="feedback_error_learning/FeedbackControllerNodelet" type="fel::graph::FeedbackControllerNodelet" base_class_type="nodelet::Nodelet">
    <description>Feedback controller u_fb = K(fb_reference - y), u = u_fb + u_ff.</description>
  </class>
  <class name="feedback_error_learning/CompensatorNodelet" type="fel::graph::CompensatorNodelet" base_class_type="nodelet::Nodelet">
    <description>Learning feedforward compensator (every configured learning law, switchable by service).</description>
  </class>
  <class name="feedback_error_learning/RecorderNodelet" type="fel::graph::RecorderNodelet" base_class_type="nodelet::Nodelet">
    <description>Trace / summary writer and bag recorder (rosbag C++ API).</description>
  </class>
  <class name="feedback_error_learning/VisualizerNodelet" type="fel::graph::VisualizerNodelet" base_class_type="nodelet::Nodelet">
    <description>tf2 frames, joint states and markers of the plant for rviz (not part of the lockstep loop).</description>
  </class>
</library>
