motionopt_benchmark(optimizer_benchmark SOURCES optimizer_benchmark.cpp
  LIBS motionopt_optim motionopt_sdf nlohmann_json::nlohmann_json TBB::tbb)
target_include_directories(optimizer_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests/optim)

# The robot example (dense mesh-sampled bodies) on a heightfield and a mesh terrain.
if(TARGET motionopt_app)
  motionopt_benchmark(robot_benchmark SOURCES robot_benchmark.cpp LIBS motionopt_app TBB::tbb)
endif()
