# Tests mirror the source tree; each folder registers its own programs.
foreach(dir kinematics io geometry optim experiments)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
