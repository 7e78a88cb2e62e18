# Warnings on for our own targets only (PCL's and VTK's headers are included as system headers).
function(hps_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unknown-pragmas)
endfunction()
