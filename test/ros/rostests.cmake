# rostest integration tests of the ROS graph (DESIGN §6), included by CMakeLists.txt: every
# test/ros/*.test starts (a part of) the graph and a python test node that waits on conditions
# with wall-clock timeouts. Each rostest gets its own master on a free port.
file(GLOB FEL_ROSTEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/*.test)
set(FEL_ROSTEST_DEPS plant_node reference_node feedback_controller_node compensator_node recorder_node
                     visualizer_node ${PROJECT_NAME}_nodelets fel_sim)
if(TARGET ${PROJECT_NAME}_rviz_plugin)
  list(APPEND FEL_ROSTEST_DEPS ${PROJECT_NAME}_rviz_plugin)
endif()
foreach(t ${FEL_ROSTEST_FILES})
  add_rostest(${t} DEPENDENCIES ${FEL_ROSTEST_DEPS})
endforeach()
