# rostest integration tests of the ROS graph (DESIGN §6), included by CMakeLists.txt: every
# test/ros/*.test starts (a part of) the graph and a python test node that waits on conditions
# with wall-clock timeouts. Each rostest gets its own master on a free port.
file(GLOB FEL_ROSTEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/*.test)
set(FEL_ROSTEST_DEPS plant_node reference_node feedback_controller_node compensator_node recorder_node
                     visualizer_node ${PROJECT_NAME}_nodelets fel_sim)
if(TARGET ${PROJECT_NAME}_rviz_plugin)
  list(APPEND FEL_ROSTEST_DEPS ${PROJECT_NAME}_rviz_plugin)
endif()
# gtest rostests (a .test file whose test node is a gtest binary of ours) are added below
list(FILTER FEL_ROSTEST_FILES EXCLUDE REGEX "/allocation_nodes\\.test$")
foreach(t ${FEL_ROSTEST_FILES})
  add_rostest(${t} DEPENDENCIES ${FEL_ROSTEST_DEPS})
endforeach()

# The adapters' per-step callbacks allocate nothing (issue #12): the nodes in the test's
# process, a counting malloc (doc/testing.md "Allocation").
if(TARGET ${PROJECT_NAME}_ros)
  add_rostest_gtest(test_allocation_nodes test/ros/allocation_nodes.test test/ros/test_allocation_nodes.cpp)
  if(TARGET test_allocation_nodes)
    target_link_libraries(test_allocation_nodes ${PROJECT_NAME}_ros)
    target_compile_options(test_allocation_nodes PRIVATE ${FEL_WARNINGS})
  endif()
endif()
