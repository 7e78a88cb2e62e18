# Command-line apps: one source file each, no algorithm inside (that lives in the libraries).
#
# hps_add_app(<name> <source> <libraries>...) builds the executable <name> from <source>,
# links it to <libraries>, turns our warnings on and installs it into bin/.
function(hps_add_app name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN})
  hps_set_warnings(${name})
  install(TARGETS ${name} RUNTIME DESTINATION bin)
endfunction()

hps_add_app(hps_generate hps_generate.cpp pcl_hierarchical_seg hps_generator pcl_common pcl_io)
hps_add_app(hps_segment hps_segment.cpp pcl_hierarchical_seg pcl_common pcl_io)
hps_add_app(hps_node hps_node.cpp pcl_hierarchical_seg pcl_common)
