# Build-time guard for DESIGN §2: the core includes only the standard library, Eigen, its own
# headers and the header-only Boost.Odeint (the continuous-time solver) with the two uBLAS
# containers its stiff stepper (rosenbrock4) works on; nothing else of Boost. One POSIX header,
# <sys/mman.h>, for the huge-page advice of the metric histories (core/sim/metrics.cpp, Linux only). Debian installs the ROS headers in /usr/include, so include paths alone cannot keep
# ROS out of the core; this check fails the build instead, naming file and line.
#   cmake -DROOTS="dir1;dir2" -P check_core_includes.cmake     (or -DFILES="f1;f2")
set(_files ${FILES})
foreach(root ${ROOTS})
  file(GLOB_RECURSE _found "${root}/*.hpp" "${root}/*.h" "${root}/*.cpp")
  list(APPEND _files ${_found})
endforeach()
set(_bad "")
foreach(f ${_files})
  file(STRINGS "${f}" _lines REGEX "^[ \t]*#[ \t]*include")
  foreach(l ${_lines})
    string(REGEX MATCH "[<\"]([^>\"]+)[>\"]" _m "${l}")
    set(h "${CMAKE_MATCH_1}")
    if(h MATCHES "^feedback_error_learning/core/" OR h MATCHES "^(unsupported/)?Eigen/"
       OR h MATCHES "^[a-z_]+$"
       OR h MATCHES "^boost/numeric/odeint(\\.hpp|/.+)$"
       OR h MATCHES "^boost/numeric/ublas/(vector|matrix)\\.hpp$"
       OR h STREQUAL "sys/mman.h")
      continue()
    endif()
    list(APPEND _bad "${f}: #include <${h}>")
  endforeach()
endforeach()
if(_bad)
  string(REPLACE ";" "\n  " _msg "${_bad}")
  message(FATAL_ERROR "The ROS-free core may include only the standard library, Eigen, "
                      "Boost.Odeint (boost/numeric/odeint, with boost/numeric/ublas/{vector,matrix}.hpp) "
                      "and feedback_error_learning/core/ headers (DESIGN.md §2):\n  ${_msg}")
endif()
