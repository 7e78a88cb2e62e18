# A user's project, as small as it gets: it finds the installed package and links one target.
# test/apps/package_consumer.sh configures it against an install tree (CMAKE_PREFIX_PATH) and
# runs it. Nothing here may refer to the source or build tree of pcl_hierarchical_seg.
cmake_minimum_required(VERSION 3.16)
project(hps_package_consumer LANGUAGES CXX)

find_package(pcl_hierarchical_seg 0.1 REQUIRED)

add_executable(hps_package_consumer main.cpp)
# One target brings the core, PCL, Eigen, the include paths and C++17.
target_link_libraries(hps_package_consumer PRIVATE pcl_hierarchical_seg::pcl_hierarchical_seg)

# For the test only: one translation unit per installed header, each including just that
# header, so a header that needs an include it does not have (or one that was not installed)
# fails here rather than in a user's project.
if(HPS_HEADER_CHECK_DIR)
  file(GLOB_RECURSE headers RELATIVE ${HPS_HEADER_CHECK_DIR} ${HPS_HEADER_CHECK_DIR}/*.h)
  set(sources)
  foreach(header ${headers})
    string(MAKE_C_IDENTIFIER ${header} name)
    set(source ${CMAKE_CURRENT_BINARY_DIR}/header_check/${name}.cpp)
    file(WRITE ${source}.in "#include <${header}>\n")
    configure_file(${source}.in ${source} COPYONLY) # rewritten only when it changes
    list(APPEND sources ${source})
  endforeach()
  add_library(hps_header_check OBJECT ${sources})
  target_link_libraries(hps_header_check PRIVATE pcl_hierarchical_seg::pcl_hierarchical_seg
                                                 pcl_hierarchical_seg::hps_generator)
endif()
