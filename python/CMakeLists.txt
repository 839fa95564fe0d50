# The Python module `motionopt`: pybind11 bindings (bindings/) over the same libraries as the
# command line, and the pure-Python package (motionopt/). The package is assembled in
# <build>/python/motionopt, so `PYTHONPATH=<build>/python` makes `import motionopt` work.
#
# Debian's interpreter, so that the module's ABI is that of the Python that has numpy and
# torch (another python3 may come first on PATH).
set(MOTIONOPT_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the module is built for")
set(PYTHON_EXECUTABLE ${MOTIONOPT_PYTHON_EXECUTABLE} CACHE FILEPATH "" FORCE)
set(Python3_EXECUTABLE ${MOTIONOPT_PYTHON_EXECUTABLE} CACHE FILEPATH "" FORCE)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "motionopt: pybind11 not found (apt-get install pybind11-dev); no Python module")
  return()
endif()

set(MOTIONOPT_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "Where the package is assembled")

# NO_EXTRAS: no LTO (our static libraries are not LTO objects; it only slows the link).
pybind11_add_module(motionopt_python MODULE NO_EXTRAS
  bindings/module.cpp
  bindings/conversions.cpp
  bindings/character_bindings.cpp
  bindings/terrain_bindings.cpp
  bindings/optimize_bindings.cpp)
target_link_libraries(motionopt_python PRIVATE motionopt_app motionopt_warnings)
set_target_properties(motionopt_python PROPERTIES
  OUTPUT_NAME _motionopt
  LIBRARY_OUTPUT_DIRECTORY ${MOTIONOPT_PYTHON_DIR}/motionopt)

# The package's Python files, copied beside the module (re-copied when they change).
file(GLOB MOTIONOPT_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/motionopt/*.py)
foreach(file ${MOTIONOPT_PY_FILES})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${MOTIONOPT_PYTHON_DIR}/motionopt/${name} COPYONLY)
endforeach()

# `cmake --install build --prefix P` puts the package in P/python (PYTHONPATH=P/python).
install(TARGETS motionopt_python LIBRARY DESTINATION python/motionopt)
install(FILES ${MOTIONOPT_PY_FILES} DESTINATION python/motionopt)
# The vdb backend's module, which the package opens from beside its extension module.
if(TARGET motionopt_vdb)
  install(TARGETS motionopt_vdb LIBRARY DESTINATION python/motionopt)
endif()
