# The experiment programs (issue 7): thin mains over the libraries. Each writes CSV, JSON and
# Markdown into --out; experiments/run_all.sh runs them all, plots come from
# experiments/scripts/plot_results.py.
#
# A program is only defined once every library and header it needs exists, so the tree
# configures while modules land.

add_library(motionopt_experiment_output STATIC experiment_output.cpp)
target_include_directories(motionopt_experiment_output PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(motionopt_experiment_output
  PUBLIC nlohmann_json::nlohmann_json TBB::tbb PRIVATE motionopt_warnings)
target_compile_definitions(motionopt_experiment_output
  PRIVATE MOTIONOPT_SHARED_DIR="${MOTIONOPT_SHARED_DIR}")

# motionopt_experiment(<name> SOURCES ... LIBS ... [HEADERS ...]): skipped, with a message,
# when a library target or a header (path from the project root) is missing.
function(motionopt_experiment name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;HEADERS" ${ARGN})
  foreach(lib ${ARG_LIBS})
    if(NOT TARGET ${lib})
      message(STATUS "motionopt: experiment ${name} skipped (no target ${lib} yet)")
      return()
    endif()
  endforeach()
  foreach(header ${ARG_HEADERS})
    if(NOT EXISTS ${PROJECT_SOURCE_DIR}/${header})
      message(STATUS "motionopt: experiment ${name} skipped (no ${header} yet)")
      return()
    endif()
  endforeach()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} motionopt_experiment_output CLI11::CLI11
                                        motionopt_warnings)
  target_compile_definitions(${name} PRIVATE MOTIONOPT_SHARED_DIR="${MOTIONOPT_SHARED_DIR}")
  set_property(GLOBAL APPEND PROPERTY MOTIONOPT_EXPERIMENT_PROGRAMS ${name})
endfunction()

set(TERRAIN_SOURCES experiment_terrains.cpp sample_points.cpp)
set(TERRAIN_HEADERS geometry/procedural_terrain.h io/motion_file.h)

motionopt_experiment(compare_sdf_backends
  SOURCES compare_sdf_backends.cpp ${TERRAIN_SOURCES}
  LIBS motionopt_sdf motionopt_geometry motionopt_geometry_scene motionopt_io
  HEADERS ${TERRAIN_HEADERS})

# The mesh backends on a level of overlapping solids against the exact union (issue 11).
motionopt_experiment(overlapping_solids
  SOURCES overlapping_solids.cpp
  LIBS motionopt_sdf motionopt_geometry
  HEADERS tests/common/overlapping_solids.h)

# experiment_motions reads PARC cases through io and the app's config loader.
set(MOTION_LIBS motionopt_app motionopt_io motionopt_optim motionopt_geometry motionopt_kinematics)
motionopt_experiment(parc_parity
  SOURCES parc_parity.cpp experiment_motions.cpp sample_points.cpp
  LIBS ${MOTION_LIBS})

foreach(program nonheightfield_terrain scaling)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${program}.cpp)
    motionopt_experiment(${program}
      SOURCES ${program}.cpp ${TERRAIN_SOURCES} experiment_motions.cpp
      LIBS motionopt_sdf motionopt_io motionopt_geometry_scene ${MOTION_LIBS}
      HEADERS ${TERRAIN_HEADERS})
  endif()
endforeach()

# footskate runs `motionopt optimize`'s library call with the configs in experiments/configs.
motionopt_experiment(footskate
  SOURCES footskate.cpp experiment_motions.cpp sample_points.cpp
  LIBS ${MOTION_LIBS})
if(TARGET footskate)
  target_compile_definitions(footskate PRIVATE MOTIONOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Their tests live in tests/experiments/programs/ (added by tests/experiments/CMakeLists.txt).
