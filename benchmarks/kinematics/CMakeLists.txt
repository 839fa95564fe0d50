motionopt_benchmark(motionopt_kinematics_benchmarks
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fk_benchmark.cpp
  LIBS motionopt_kinematics)
