# The algorithmic core: Eigen only, no PCL headers, fast to compile and test.
file(GLOB HPS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp)
add_library(hps_core ${HPS_CORE_SOURCES})
add_library(pcl_hierarchical_seg::hps_core ALIAS hps_core)
target_include_directories(hps_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(hps_core PUBLIC Eigen3::Eigen PRIVATE Boost::boost OpenMP::OpenMP_CXX)
hps_set_warnings(hps_core)

# The ground-truth model generator (Eigen only): CAD-like parts with per-point labels.
file(GLOB HPS_GENERATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/generator/*.cpp)
add_library(hps_generator STATIC ${HPS_GENERATOR_SOURCES})
add_library(pcl_hierarchical_seg::hps_generator ALIAS hps_generator)
target_link_libraries(hps_generator PUBLIC hps_core PRIVATE nlohmann_json::nlohmann_json)
hps_set_warnings(hps_generator)

# The PCL face of the module: thin template adapters over the core, instantiated once
# for the common point types in src/*.cpp.
file(GLOB HPS_PCL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pcl_hierarchical_seg ${HPS_PCL_SOURCES})
add_library(pcl_hierarchical_seg::pcl_hierarchical_seg ALIAS pcl_hierarchical_seg)
target_link_libraries(pcl_hierarchical_seg
  PUBLIC hps_core pcl_common pcl_search pcl_kdtree pcl_features pcl_filters pcl_segmentation pcl_io
    FLANN::FLANN # the k-NN asks its index directly (impl/neighbour_search.hpp)
  PRIVATE OpenMP::OpenMP_CXX Boost::boost nlohmann_json::nlohmann_json yaml-cpp)
hps_set_warnings(pcl_hierarchical_seg)
