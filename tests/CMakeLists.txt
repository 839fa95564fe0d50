# Tests mirror the source tree: tests/<module>/*_test.cpp form one program per module
# (tests/<module>/CMakeLists.txt may add more, e.g. for a backend).
foreach(dir kinematics io geometry optim experiments slurm python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
