cmake_minimum_required(VERSION 3.16)
project(feedback_error_learning LANGUAGES CXX)

# ---------------------------------------------------------------------------------------------
# Build settings. Our own code is compiled with warnings as errors; third-party headers are
# included as SYSTEM so their warnings do not count.
# ---------------------------------------------------------------------------------------------
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()
set(FEL_WARNINGS -Wall -Wextra -Wpedantic -Werror -Wno-deprecated-copy)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 QUIET CONFIG)
find_package(Threads REQUIRED)

find_package(catkin REQUIRED COMPONENTS
  roscpp rosbag std_msgs std_srvs rosgraph_msgs diagnostic_msgs diagnostic_updater
  nodelet pluginlib topic_tools message_generation)

# ---------------------------------------------------------------------------------------------
# Messages and services
# ---------------------------------------------------------------------------------------------
file(GLOB FEL_MSG_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/msg CONFIGURE_DEPENDS msg/*.msg)
file(GLOB FEL_SRV_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/srv CONFIGURE_DEPENDS srv/*.srv)
add_message_files(FILES ${FEL_MSG_FILES})
add_service_files(FILES ${FEL_SRV_FILES})
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_config ${PROJECT_NAME}_ros
  CATKIN_DEPENDS roscpp rosbag std_msgs std_srvs rosgraph_msgs diagnostic_msgs
                 diagnostic_updater nodelet pluginlib topic_tools message_runtime
  DEPENDS EIGEN3)

# ---------------------------------------------------------------------------------------------
# 1. The ROS-free core: Eigen + STL only. No catkin include directories reach this target, so a
#    `#include <ros/...>` under core/ fails to compile (DESIGN.md §2).
# ---------------------------------------------------------------------------------------------
file(GLOB_RECURSE FEL_CORE_SRC CONFIGURE_DEPENDS src/core/*.cpp)
add_library(${PROJECT_NAME}_core SHARED ${FEL_CORE_SRC})
target_include_directories(${PROJECT_NAME}_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(${PROJECT_NAME}_core PUBLIC Eigen3::Eigen Threads::Threads)
target_compile_options(${PROJECT_NAME}_core PRIVATE ${FEL_WARNINGS})
# Debian's ROS headers live in /usr/include, so the include path cannot keep them out: this
# check fails the build when a core file includes anything but std, Eigen and core headers.
add_custom_target(${PROJECT_NAME}_core_include_check
  COMMAND ${CMAKE_COMMAND}
    "-DROOTS=${CMAKE_CURRENT_SOURCE_DIR}/include/${PROJECT_NAME}/core\;${CMAKE_CURRENT_SOURCE_DIR}/src/core"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_core_includes.cmake
  COMMENT "Checking that the core includes no ROS or file-format headers")
add_dependencies(${PROJECT_NAME}_core ${PROJECT_NAME}_core_include_check)

# ---------------------------------------------------------------------------------------------
# 2. Configuration and file formats (yaml-cpp, nlohmann-json): experiment YAML -> core Params,
#    trace CSV, summary JSON, parameter files. Still ROS-free.
# ---------------------------------------------------------------------------------------------
file(GLOB_RECURSE FEL_CONFIG_SRC CONFIGURE_DEPENDS src/config/*.cpp)
add_library(${PROJECT_NAME}_config SHARED ${FEL_CONFIG_SRC})
target_link_libraries(${PROJECT_NAME}_config PUBLIC ${PROJECT_NAME}_core yaml-cpp
  nlohmann_json::nlohmann_json)
target_compile_options(${PROJECT_NAME}_config PRIVATE ${FEL_WARNINGS})

# ---------------------------------------------------------------------------------------------
# 3. Offline runner fel_sim (no roscore)
# ---------------------------------------------------------------------------------------------
file(GLOB FEL_SIM_SRC CONFIGURE_DEPENDS src/tools/fel_sim/*.cpp)
add_executable(fel_sim ${FEL_SIM_SRC})
target_link_libraries(fel_sim PRIVATE ${PROJECT_NAME}_config)
if(TARGET CLI11::CLI11)
  target_link_libraries(fel_sim PRIVATE CLI11::CLI11)
endif()
target_compile_options(fel_sim PRIVATE ${FEL_WARNINGS})
# The thesis tables (random search) for fel_sim's defaults.
target_compile_definitions(fel_sim PRIVATE FEL_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/noguchi")
set_target_properties(fel_sim PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
# Also at a stable, short path for scripts and tests.
add_custom_command(TARGET fel_sim POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:fel_sim> ${CMAKE_BINARY_DIR}/fel_sim)

# ---------------------------------------------------------------------------------------------
# 4. ROS adapters, nodes and nodelets
# ---------------------------------------------------------------------------------------------
file(GLOB_RECURSE FEL_ROS_SRC CONFIGURE_DEPENDS src/ros/*.cpp)
if(FEL_ROS_SRC)
  add_library(${PROJECT_NAME}_ros SHARED ${FEL_ROS_SRC})
  target_include_directories(${PROJECT_NAME}_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_ros PUBLIC ${PROJECT_NAME}_config ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
  target_compile_options(${PROJECT_NAME}_ros PRIVATE ${FEL_WARNINGS})

  # src/nodes/<name>_main.cpp -> executable <name>_node (the type the launch files start).
  file(GLOB FEL_NODE_SRC CONFIGURE_DEPENDS src/nodes/*_main.cpp)
  foreach(src ${FEL_NODE_SRC})
    get_filename_component(main ${src} NAME_WE)
    string(REGEX REPLACE "_main$" "_node" node ${main})
    add_executable(${node} ${src})
    target_link_libraries(${node} PRIVATE ${PROJECT_NAME}_ros)
    target_compile_options(${node} PRIVATE ${FEL_WARNINGS})
    list(APPEND FEL_NODE_TARGETS ${node})
  endforeach()

  file(GLOB FEL_NODELET_SRC CONFIGURE_DEPENDS src/nodelets/*.cpp)
  if(FEL_NODELET_SRC)
    add_library(${PROJECT_NAME}_nodelets SHARED ${FEL_NODELET_SRC})
    target_link_libraries(${PROJECT_NAME}_nodelets PRIVATE ${PROJECT_NAME}_ros)
    target_compile_options(${PROJECT_NAME}_nodelets PRIVATE ${FEL_WARNINGS})
  endif()
endif()

# ---------------------------------------------------------------------------------------------
# 5. Benchmarks (not tests: they print ratios against a baseline measured in the same run)
# ---------------------------------------------------------------------------------------------
file(GLOB FEL_BENCH_SRC CONFIGURE_DEPENDS bench/*.cpp)
find_package(benchmark QUIET)  # Debian's libbenchmark-dev: bench_laws (Google Benchmark)
foreach(src ${FEL_BENCH_SRC})
  get_filename_component(b ${src} NAME_WE)
  if(b STREQUAL "bench_laws" AND NOT benchmark_FOUND)
    message(STATUS "feedback_error_learning: no Google Benchmark (libbenchmark-dev), bench_laws not built")
    continue()
  endif()
  add_executable(${b} ${src})
  target_link_libraries(${b} PRIVATE ${PROJECT_NAME}_config)
  if(b STREQUAL "bench_laws")
    target_link_libraries(${b} PRIVATE benchmark::benchmark)
  endif()
  target_compile_options(${b} PRIVATE ${FEL_WARNINGS})
  target_compile_definitions(${b} PRIVATE FEL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endforeach()
# bench/ros/: benchmarks that need roscpp (the raw round trip), in devel's lib dir for rosrun.
file(GLOB FEL_ROS_BENCH_SRC CONFIGURE_DEPENDS bench/ros/*.cpp)
if(FEL_ROS_SRC)
  foreach(src ${FEL_ROS_BENCH_SRC})
    get_filename_component(b ${src} NAME_WE)
    add_executable(${b} ${src})
    target_link_libraries(${b} PRIVATE ${PROJECT_NAME}_ros)
    target_compile_options(${b} PRIVATE ${FEL_WARNINGS})
    set_target_properties(${b} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  endforeach()
endif()

# ---------------------------------------------------------------------------------------------
# Install
# ---------------------------------------------------------------------------------------------
install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_config fel_sim
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch config data DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
  OPTIONAL)

# ---------------------------------------------------------------------------------------------
# Tests: unit (gtest on the core), reproduction (thesis claims), ros (rostest)
# ---------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  set(FEL_TEST_DEFS FEL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                    FEL_BINARY_DIR="${CMAKE_BINARY_DIR}")
  file(GLOB FEL_UNIT_SRC CONFIGURE_DEPENDS test/unit/*.cpp)
  if(FEL_UNIT_SRC)
    catkin_add_gtest(fel_unit_tests ${FEL_UNIT_SRC})
    # Unit tests see only the core and the config layer: no ROS.
    target_link_libraries(fel_unit_tests ${PROJECT_NAME}_config gtest_main)
    target_compile_definitions(fel_unit_tests PRIVATE ${FEL_TEST_DEFS})
    add_dependencies(fel_unit_tests fel_sim)
  endif()
  file(GLOB FEL_REPRO_SRC CONFIGURE_DEPENDS test/reproduction/*.cpp)
  if(FEL_REPRO_SRC)
    catkin_add_gtest(fel_reproduction_tests ${FEL_REPRO_SRC} TIMEOUT 3000)
    target_link_libraries(fel_reproduction_tests ${PROJECT_NAME}_config gtest_main)
    target_compile_definitions(fel_reproduction_tests PRIVATE ${FEL_TEST_DEFS})
    add_dependencies(fel_reproduction_tests fel_sim)
  endif()
  # Python cross-checks (scipy) and other script tests: test/scripts/test_*.py, each writing
  # a JUnit XML file that catkin_test_results counts.
  file(GLOB FEL_PY_TESTS CONFIGURE_DEPENDS test/scripts/test_*.py)
  foreach(py ${FEL_PY_TESTS})
    get_filename_component(name ${py} NAME_WE)
    set(xml ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-${name}.xml)
    catkin_run_tests_target(pytest ${name} pytest-${name}.xml
      COMMAND "/usr/bin/python3 ${py} --junit ${xml} --fel-sim ${CMAKE_BINARY_DIR}/fel_sim --source ${CMAKE_CURRENT_SOURCE_DIR}"
      DEPENDENCIES fel_sim)
  endforeach()
  # rostest integration tests: test/ros/*.test, with their gtest sources test/ros/*.cpp
  find_package(rostest QUIET)
  if(rostest_FOUND)
    include(test/ros/rostests.cmake OPTIONAL)
  endif()
endif()
