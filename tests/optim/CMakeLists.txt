# The optim tests read PARC's case files directly with nlohmann_json (no motionopt_io needed).
file(GLOB OPTIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
motionopt_test(motionopt_optim_tests SOURCES ${OPTIM_TEST_SOURCES}
  LIBS motionopt_optim nlohmann_json::nlohmann_json TBB::tbb)
