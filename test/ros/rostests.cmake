# rostest integration tests of the ROS graph (DESIGN §6), included by CMakeLists.txt: every
# test/ros/*.test starts (a part of) the graph and a python test node that waits on conditions
# with wall-clock timeouts. Each rostest gets its own master on a free port.
file(GLOB FEL_ROSTEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/*.test)
foreach(t ${FEL_ROSTEST_FILES})
  add_rostest(${t} DEPENDENCIES plant_node reference_node feedback_controller_node compensator_node
                                recorder_node ${PROJECT_NAME}_nodelets fel_sim)
endforeach()
