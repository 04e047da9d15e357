# ROS 2 from pip wheels: their exported <pkg>__rosidl_generator_py targets name the include
# folders of the machine the wheels were built on (/opt/python/...). Include this file after
# rosidl_generate_interfaces() to point such targets at this interpreter's Python and NumPy
# headers. A normal ROS install (whose include folders exist) is left untouched.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development NumPy)
get_property(_imported DIRECTORY PROPERTY IMPORTED_TARGETS)
foreach(_target IN LISTS _imported)
  if(_target MATCHES "__rosidl_generator_py$")
    get_target_property(_dirs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
    set(_stale FALSE)
    foreach(_dir IN LISTS _dirs)
      if(NOT EXISTS "${_dir}")
        set(_stale TRUE)
      endif()
    endforeach()
    if(_stale)
      set_target_properties(${_target} PROPERTIES
        INTERFACE_INCLUDE_DIRECTORIES "${Python3_INCLUDE_DIRS};${Python3_NumPy_INCLUDE_DIRS}")
    endif()
  endif()
endforeach()
