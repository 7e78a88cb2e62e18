# Benchmarks and quality evaluations (Release builds; not part of the test suite).
add_executable(hps_eval_generator evaluate_generator.cpp)
target_link_libraries(hps_eval_generator PRIVATE hps_core hps_generator)
hps_set_warnings(hps_eval_generator)
