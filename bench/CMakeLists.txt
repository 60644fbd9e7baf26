# Google Benchmark programs for the hot paths; bench/run_benchmarks.sh runs
# them beside the reference implementations and writes docs/benchmarks.md.
find_package(benchmark REQUIRED)
file(GLOB GMAW_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(bench_source ${GMAW_BENCHES})
  get_filename_component(bench_name ${bench_source} NAME_WE)
  add_executable(${bench_name} ${bench_source})
  target_link_libraries(${bench_name} PRIVATE gmaw::pipeline benchmark::benchmark)
  target_compile_definitions(${bench_name} PRIVATE GMAW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gmaw_warnings(${bench_name})
endforeach()
