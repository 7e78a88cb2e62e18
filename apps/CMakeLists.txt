# Command-line apps: one source file each, no algorithm inside (that lives in the libraries).
#
# Their large allocations go on transparent huge pages (common/huge_page_allocation.cpp,
# docs/SPEED.md): an object library, so that its operator new is always linked in.
add_library(hps_huge_pages OBJECT common/huge_page_allocation.cpp)
hps_set_warnings(hps_huge_pages)
#
# hps_add_app(<name> <source> <libraries>...) builds the executable <name> from <source>,
# links it to <libraries>, turns our warnings on and installs it into bin/.
function(hps_add_app name source)
  add_executable(${name} ${source} $<TARGET_OBJECTS:hps_huge_pages>)
  target_link_libraries(${name} PRIVATE ${ARGN})
  hps_set_warnings(${name})
  install(TARGETS ${name} RUNTIME DESTINATION bin)
endfunction()

hps_add_app(hps_generate hps_generate.cpp pcl_hierarchical_seg hps_generator pcl_common pcl_io)
hps_add_app(hps_segment hps_segment.cpp pcl_hierarchical_seg pcl_common pcl_io)
# --dendrogram-out: drawn here, PNG encoded by VTK's image writer (no rendering, no X)
target_sources(hps_segment PRIVATE dendrogram/dendrogram.cpp)
target_link_libraries(hps_segment PRIVATE VTK::IOImage VTK::CommonDataModel VTK::CommonCore)

# hps_viewer: the window and its parts in viewer/ (VTK headers are slow: few files).
hps_add_app(hps_viewer hps_viewer.cpp pcl_hierarchical_seg pcl_common pcl_io pcl_search
            pcl_visualization)
target_sources(hps_viewer PRIVATE viewer/hierarchy_viewer.cpp viewer/hierarchy_walk.cpp
               viewer/hierarchy_interactor_style.cpp viewer/primitive_shapes.cpp
               viewer/x_display.cpp)
find_package(X11 QUIET) # to say "no X display" instead of VTK aborting
if(TARGET X11::X11)
  target_link_libraries(hps_viewer PRIVATE X11::X11)
  target_compile_definitions(hps_viewer PRIVATE HPS_VIEWER_HAVE_X11)
endif()
# hps_png_stats: the colours of a PNG, for test/apps/hps_viewer.sh (not installed; built with
# the viewer so that the test finds it).
add_executable(hps_png_stats viewer/png_stats.cpp)
target_link_libraries(hps_png_stats PRIVATE VTK::IOImage VTK::CommonDataModel VTK::CommonCore)
hps_set_warnings(hps_png_stats)
add_dependencies(hps_viewer hps_png_stats)
hps_add_app(hps_node hps_node.cpp pcl_hierarchical_seg pcl_common)
