# The PyPI ros-* wheels' <pkg>::<pkg>__rosidl_generator_py targets carry
# INTERFACE_INCLUDE_DIRECTORIES of the wheel build container (/opt/python/cp311-cp311/...).
# CMake's generate step rejects imported targets with non-existent include directories, so
# remove those entries after the find_package() calls. rosidl_generator_py adds the local
# Python and NumPy include directories itself, so nothing needed is lost.
function(ros_wheels_strip_missing_include_dirs)
  get_property(_targets DIRECTORY "${CMAKE_SOURCE_DIR}" PROPERTY IMPORTED_TARGETS)
  foreach(_t IN LISTS _targets)
    get_target_property(_inc ${_t} INTERFACE_INCLUDE_DIRECTORIES)
    if(NOT _inc)
      continue()
    endif()
    set(_keep "")
    set(_dropped "")
    foreach(_d IN LISTS _inc)
      if(_d MATCHES "^\\$<" OR EXISTS "${_d}")
        list(APPEND _keep "${_d}")
      else()
        list(APPEND _dropped "${_d}")
      endif()
    endforeach()
    if(_dropped)
      set_property(TARGET ${_t} PROPERTY INTERFACE_INCLUDE_DIRECTORIES "${_keep}")
      message(STATUS "ros-wheels fix: dropped missing include dirs from ${_t}")
    endif()
  endforeach()
endfunction()

ros_wheels_strip_missing_include_dirs()
