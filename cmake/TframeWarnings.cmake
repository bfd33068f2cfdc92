# tframe_warnings(target): the warning set of tframe's own targets (never forced on
# consumers of the library).
function(tframe_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
  if(TFRAME_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
