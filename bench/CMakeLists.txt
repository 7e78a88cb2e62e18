# Benchmarks and quality evaluations (Release builds; not part of the test suite).
add_executable(hps_eval_generator evaluate_generator.cpp)
target_link_libraries(hps_eval_generator PRIVATE hps_core hps_generator)
hps_set_warnings(hps_eval_generator)

# Real data (docs/REAL_DATA.md): read from $HPS_DATA_DIR, else ../shared/data beside the repo.
get_filename_component(HPS_BENCH_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
foreach(tool shrec fit4cad)
  add_executable(hps_eval_${tool} evaluate_${tool}.cpp)
  target_link_libraries(hps_eval_${tool} PRIVATE hps_core)
  target_compile_definitions(hps_eval_${tool} PRIVATE HPS_DEFAULT_DATA_DIR="${HPS_BENCH_DATA_DIR}")
  hps_set_warnings(hps_eval_${tool})
endforeach()
