# One Google Benchmark program per *_benchmark.cpp. They link the backend factory when it
# exists (so backend benchmarks can be added here by just dropping a file), else the core.
file(GLOB GEOMETRY_BENCHMARK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
if(TARGET motionopt_sdf)
  set(GEOMETRY_BENCHMARK_LIBS motionopt_sdf)
else()
  set(GEOMETRY_BENCHMARK_LIBS motionopt_geometry)
endif()
foreach(source ${GEOMETRY_BENCHMARK_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  motionopt_benchmark(motionopt_${name} SOURCES ${source}
    LIBS ${GEOMETRY_BENCHMARK_LIBS} nlohmann_json::nlohmann_json)
endforeach()
