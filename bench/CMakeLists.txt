# Benchmarks and quality evaluations (Release builds; not part of the test suite).
# Real data (docs/REAL_DATA.md): read from $HPS_DATA_DIR, else ../shared/data beside the repo.
get_filename_component(HPS_BENCH_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

add_executable(hps_eval_generator evaluate_generator.cpp)
target_link_libraries(hps_eval_generator PRIVATE hps_core hps_generator)
# bench_args.h (lists, CSV) needs the data default even where no data is read.
target_compile_definitions(hps_eval_generator PRIVATE HPS_DEFAULT_DATA_DIR="${HPS_BENCH_DATA_DIR}")
hps_set_warnings(hps_eval_generator)
# What the ground truth itself scores labelled by the nearer primitive or the nearer surface.
add_executable(hps_eval_ceiling evaluate_ceiling.cpp)
target_link_libraries(hps_eval_ceiling PRIVATE hps_core hps_generator)
target_compile_definitions(hps_eval_ceiling PRIVATE HPS_DEFAULT_DATA_DIR="${HPS_BENCH_DATA_DIR}")
hps_set_warnings(hps_eval_ceiling)
if(HPS_BUILD_TESTS)
  add_test(NAME bench.ceiling_smoke
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ceiling_smoke.sh $<TARGET_FILE:hps_eval_ceiling>)
  set_tests_properties(bench.ceiling_smoke PROPERTIES TIMEOUT 300)
endif()
foreach(tool shrec fit4cad)
  add_executable(hps_eval_${tool} evaluate_${tool}.cpp)
  target_link_libraries(hps_eval_${tool} PRIVATE hps_core)
  target_compile_definitions(hps_eval_${tool} PRIVATE HPS_DEFAULT_DATA_DIR="${HPS_BENCH_DATA_DIR}")
  hps_set_warnings(hps_eval_${tool})
endforeach()
# Clouds sampled from the CAD meshes (no labels; io/mesh_io.h reads STL through PCL).
add_executable(hps_eval_meshes evaluate_meshes.cpp)
target_link_libraries(hps_eval_meshes PRIVATE pcl_hierarchical_seg)
target_compile_definitions(hps_eval_meshes PRIVATE HPS_DEFAULT_DATA_DIR="${HPS_BENCH_DATA_DIR}")
hps_set_warnings(hps_eval_meshes)
# --set NAME=VALUE (bench_settings.h) reads the library's parameter table (io/config.h).
target_link_libraries(hps_eval_fit4cad PRIVATE pcl_hierarchical_seg)
target_link_libraries(hps_eval_generator PRIVATE pcl_hierarchical_seg)

# Speed (docs/SPEED.md): hps_bench_speed times hps_segment end to end as a child process,
# hps_bench_knn compares k-NN searches, hps_bench_plot draws the CSV with VTK's charts.
# They use bench_args.h's option walk and CSV, not its data directory (which it needs defined).
if(TARGET hps_segment)
  add_executable(hps_bench_speed speed_benchmark.cpp)
  target_link_libraries(hps_bench_speed PRIVATE pcl_hierarchical_seg hps_generator pcl_io)
  target_compile_definitions(hps_bench_speed PRIVATE HPS_SEGMENT_EXE="$<TARGET_FILE:hps_segment>")
  target_compile_definitions(hps_bench_speed PRIVATE HPS_DEFAULT_DATA_DIR="${HPS_BENCH_DATA_DIR}")
  add_dependencies(hps_bench_speed hps_segment)
  hps_set_warnings(hps_bench_speed)
endif()

add_executable(hps_bench_knn knn_benchmark.cpp)
target_link_libraries(hps_bench_knn PRIVATE pcl_hierarchical_seg hps_generator pcl_kdtree pcl_io
                      OpenMP::OpenMP_CXX)
target_compile_definitions(hps_bench_knn PRIVATE HPS_DEFAULT_DATA_DIR="${HPS_BENCH_DATA_DIR}")
hps_set_warnings(hps_bench_knn)

find_package(VTK COMPONENTS ChartsCore ViewsContext2D RenderingContextOpenGL2 RenderingOpenGL2
             RenderingFreeType InteractionStyle IOImage QUIET)
if(VTK_FOUND)
  add_executable(hps_bench_plot plot_speed.cpp)
  target_link_libraries(hps_bench_plot PRIVATE VTK::ChartsCore VTK::ViewsContext2D
                        VTK::RenderingContextOpenGL2 VTK::RenderingOpenGL2
                        VTK::RenderingFreeType VTK::InteractionStyle VTK::IOImage)
  vtk_module_autoinit(TARGETS hps_bench_plot MODULES VTK::ChartsCore VTK::ViewsContext2D
                      VTK::RenderingContextOpenGL2 VTK::RenderingOpenGL2
                      VTK::RenderingFreeType VTK::InteractionStyle VTK::IOImage)
  target_compile_definitions(hps_bench_plot PRIVATE HPS_DEFAULT_DATA_DIR="${HPS_BENCH_DATA_DIR}")
  hps_set_warnings(hps_bench_plot)
endif()

# Smoke test: one run at 10k points writes the CSV's columns with plausible values (no timing).
if(TARGET hps_bench_speed AND HPS_BUILD_TESTS)
  add_test(NAME bench.speed_smoke
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/speed_smoke.sh $<TARGET_FILE:hps_bench_speed>)
  set_tests_properties(bench.speed_smoke PROPERTIES TIMEOUT 300)
endif()
