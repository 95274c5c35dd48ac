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
# Boost.Odeint (header-only; Debian's libboost-dev): the core's continuous-time solver.
find_package(Boost 1.65 REQUIRED)

find_package(catkin REQUIRED COMPONENTS
  roscpp rosbag std_msgs std_srvs rosgraph_msgs diagnostic_msgs diagnostic_updater
  nodelet pluginlib topic_tools message_generation
  tf2_ros geometry_msgs sensor_msgs visualization_msgs dynamic_reconfigure)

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
                 tf2_ros geometry_msgs sensor_msgs visualization_msgs dynamic_reconfigure
  DEPENDS EIGEN3)

# ---------------------------------------------------------------------------------------------
# 1. The ROS-free core: Eigen + STL (+ the header-only Boost.Odeint) only. No catkin include
#    directories reach this target, so a `#include <ros/...>` under core/ fails to compile
#    (DESIGN.md §2).
# ---------------------------------------------------------------------------------------------
file(GLOB_RECURSE FEL_CORE_SRC CONFIGURE_DEPENDS src/core/*.cpp)
add_library(${PROJECT_NAME}_core SHARED ${FEL_CORE_SRC})
target_include_directories(${PROJECT_NAME}_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(${PROJECT_NAME}_core PUBLIC Eigen3::Eigen Threads::Threads)
# Headers only (Boost.Odeint, used in src/core/sim/continuous_solver.cpp): no library is linked.
target_include_directories(${PROJECT_NAME}_core SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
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
# The thesis tables (random search) for fel_sim's defaults: the source tree's, or the installed
# copy when the source tree is gone (an install space).
target_compile_definitions(fel_sim PRIVATE FEL_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/noguchi"
  FEL_INSTALL_DATA_DIR="${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}/data/noguchi")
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
# 4b. The rviz plugin (display feedback_error_learning/Plot, panel feedback_error_learning/Control;
#     plugin_description.xml). Its logic (plot buffers, field paths, the panel's requests) is a
#     library without Qt or ROS, always built and unit-tested; the plugin itself only where
#     librviz-dev (and Qt 5) are installed.
# ---------------------------------------------------------------------------------------------
file(GLOB FEL_RVIZ_LOGIC_SRC CONFIGURE_DEPENDS src/rviz/*.cpp)
add_library(${PROJECT_NAME}_rviz_logic SHARED ${FEL_RVIZ_LOGIC_SRC})
target_include_directories(${PROJECT_NAME}_rviz_logic PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_options(${PROJECT_NAME}_rviz_logic PRIVATE ${FEL_WARNINGS})
find_package(rviz QUIET)
find_package(Qt5 QUIET COMPONENTS Widgets)
if(rviz_FOUND AND Qt5Widgets_FOUND AND TARGET ${PROJECT_NAME}_ros)
  file(GLOB FEL_RVIZ_PLUGIN_SRC CONFIGURE_DEPENDS src/rviz/plugin/*.cpp)
  file(GLOB FEL_RVIZ_PLUGIN_HDR CONFIGURE_DEPENDS include/${PROJECT_NAME}/rviz/plugin/*.hpp)
  add_library(${PROJECT_NAME}_rviz_plugin SHARED ${FEL_RVIZ_PLUGIN_SRC} ${FEL_RVIZ_PLUGIN_HDR})
  set_target_properties(${PROJECT_NAME}_rviz_plugin PROPERTIES AUTOMOC ON)
  target_include_directories(${PROJECT_NAME}_rviz_plugin SYSTEM PRIVATE ${rviz_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_rviz_plugin PRIVATE ${PROJECT_NAME}_rviz_logic ${rviz_LIBRARIES}
    ${catkin_LIBRARIES} Qt5::Widgets)
  add_dependencies(${PROJECT_NAME}_rviz_plugin ${${PROJECT_NAME}_EXPORTED_TARGETS})
  # rviz's and Ogre's headers warn under -Wpedantic; our own code is still -Wall -Wextra -Werror.
  target_compile_options(${PROJECT_NAME}_rviz_plugin PRIVATE -Wall -Wextra -Werror)
  message(STATUS "feedback_error_learning: building the rviz plugin (rviz ${rviz_VERSION})")
else()
  message(STATUS "feedback_error_learning: rviz (librviz-dev) or Qt 5 not found: no rviz plugin")
endif()

# ---------------------------------------------------------------------------------------------
# 5. Benchmarks (not tests: they print ratios against a baseline measured in the same run; not
#    installed). -DFEL_BUILD_BENCHMARKS=OFF skips them (the install-space test's workspace).
# ---------------------------------------------------------------------------------------------
option(FEL_BUILD_BENCHMARKS "build the benchmarks in bench/" ON)
if(FEL_BUILD_BENCHMARKS)
  file(GLOB FEL_BENCH_SRC CONFIGURE_DEPENDS bench/*.cpp)
  find_package(benchmark QUIET)  # Debian's libbenchmark-dev: bench_laws (Google Benchmark)
endif()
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
  list(APPEND FEL_BENCH_TARGETS ${b})
endforeach()
# bench/ros/: benchmarks that need roscpp (the raw round trip), in devel's lib dir for rosrun.
file(GLOB FEL_ROS_BENCH_SRC CONFIGURE_DEPENDS bench/ros/*.cpp)
if(FEL_ROS_SRC AND FEL_BUILD_BENCHMARKS)
  foreach(src ${FEL_ROS_BENCH_SRC})
    get_filename_component(b ${src} NAME_WE)
    add_executable(${b} ${src})
    target_link_libraries(${b} PRIVATE ${PROJECT_NAME}_ros)
    target_compile_options(${b} PRIVATE ${FEL_WARNINGS})
    set_target_properties(${b} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  endforeach()
endif()

# ---------------------------------------------------------------------------------------------
# Install: everything a user runs, so that the install space runs every launch file as the devel
# space does (doc/installing.md). Generic on purpose: a new node in src/nodes/, a new library
# target, a new plugin description (*.xml) at the package root, a new Python script in scripts/
# or one of the share folders below is installed with no change here.
# ---------------------------------------------------------------------------------------------
# Every library and executable target defined above this line (define new ones above it; the
# tests come below and are not installed), except the benchmarks.
get_property(FEL_TARGETS DIRECTORY PROPERTY BUILDSYSTEM_TARGETS)
foreach(t ${FEL_TARGETS})
  get_target_property(type ${t} TYPE)
  if(type MATCHES "^(SHARED|STATIC|MODULE)_LIBRARY$" OR (type STREQUAL "EXECUTABLE" AND NOT t IN_LIST FEL_BENCH_TARGETS))
    list(APPEND FEL_INSTALL_TARGETS ${t})
  endif()
endforeach()
install(TARGETS ${FEL_INSTALL_TARGETS}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
# Plugin descriptions exported in package.xml (nodelet_plugins.xml, ...); catkin installs package.xml.
file(GLOB FEL_PLUGIN_XML CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.xml)
list(FILTER FEL_PLUGIN_XML EXCLUDE REGEX "/package\\.xml$")
install(FILES ${FEL_PLUGIN_XML} DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# Launch files, experiment YAMLs, the theses' tables, and the folders of rviz configs, robot
# descriptions, meshes and dynamic_reconfigure definitions where they exist.
foreach(dir launch config data rviz urdf meshes cfg)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir})
    install(DIRECTORY ${dir} DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
  endif()
endforeach()
# Every Python program in scripts/ (wait_for_experiments.py, run_experiment, plotting, ...); the
# shell scripts are repository tools.
file(GLOB FEL_SCRIPT_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/*)
foreach(f ${FEL_SCRIPT_FILES})
  file(STRINGS ${f} shebang LIMIT_COUNT 1)
  if(shebang MATCHES "^#!.*python")
    list(APPEND FEL_PY_SCRIPTS ${f})
  endif()
endforeach()
catkin_install_python(PROGRAMS ${FEL_PY_SCRIPTS} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# experiment.launch runs the YAML check by path ($(find feedback_error_learning)/scripts/...),
# which in an install space is the share directory.
install(PROGRAMS scripts/fel_check_config.py DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/scripts)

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
    target_link_libraries(fel_unit_tests ${PROJECT_NAME}_config ${PROJECT_NAME}_rviz_logic gtest_main)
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
