find_package(GTest REQUIRED)
include(GoogleTest)

# Tests that read ../shared/data take the directory from HPS_DATA_DIR at run time and fall back
# to this default; they skip with a message when it is absent.
get_filename_component(HPS_DEFAULT_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

# One executable per test directory: core (Eigen only, fast), generator, pcl (adapters).
function(hps_add_test_suite name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    HPS_DEFAULT_DATA_DIR="${HPS_DEFAULT_DATA_DIR}"
    HPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HPS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  hps_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

hps_add_test_suite(hps_core_tests core hps_core hps_generator)
hps_add_test_suite(hps_generator_tests generator hps_generator nlohmann_json::nlohmann_json)
hps_add_test_suite(hps_pcl_tests pcl pcl_hierarchical_seg hps_generator nlohmann_json::nlohmann_json)
# The apps' operator new (apps/common), linked in as the apps link it.
if(TARGET hps_huge_pages)
  hps_add_test_suite(hps_app_support_tests app_support)
  target_sources(hps_app_support_tests PRIVATE $<TARGET_OBJECTS:hps_huge_pages>)
endif()

# Command-line and packaging tests (shell scripts in apps/), run against the built apps.
file(GLOB HPS_APP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.sh)
foreach(script ${HPS_APP_TESTS})
  get_filename_component(test_name ${script} NAME_WE)
  add_test(NAME apps.${test_name}
    COMMAND bash ${script} $<TARGET_FILE_DIR:hps_core> ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(apps.${test_name} PROPERTIES TIMEOUT 900
    ENVIRONMENT "HPS_BIN_DIR=${PROJECT_BINARY_DIR}/apps;HPS_DEFAULT_DATA_DIR=${HPS_DEFAULT_DATA_DIR}")
endforeach()
