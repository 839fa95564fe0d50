# The motionopt command line and experiment programs: thin mains over the libraries.
foreach(dir app cli viewer programs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
