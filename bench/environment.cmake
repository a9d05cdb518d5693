# Environment benchmarks: ns per call of the models (those a vehicle calls every tick and the rest).
# Run: formsim-bench-environment (Google Benchmark options apply, e.g. --benchmark_filter=Igrf).
file(GLOB FORMSIM_ENVIRONMENT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/environment/*.cpp)
if(TARGET environment AND FORMSIM_ENVIRONMENT_BENCH_SOURCES)
  add_executable(formsim-bench-environment ${FORMSIM_ENVIRONMENT_BENCH_SOURCES})
  target_link_libraries(formsim-bench-environment PRIVATE formsim::environment benchmark::benchmark benchmark::benchmark_main)
  formsim_warnings(formsim-bench-environment)
endif()
