<library path="lib/libfeedback_error_learning_rviz_plugin">
  <class name="feedback_error_learning/Plot" type="fel::rviz_plugin::PlotDisplay" base_class_type="rviz::Display">
    <description>Live curves of numeric fields of the loop topics (e, u_fb, u_ff, w, y, theta, ...) over a sliding window of sim time.</description>
  </class>
  <class name="feedback_error_learning/Control" type="fel::rviz_plugin::ControlPanel" base_class_type="rviz::Panel">
    <description>Switches the learning law, freezes / resumes learning, resets, saves and loads parameters through the compensator's services, and shows each answer.</description>
  </class>
</library>
