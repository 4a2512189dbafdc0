# Modules: parts of Plateau loaded when first used (core/common/module.h, docs/design.md §8.1).
#
# plateau_add_module(<name> sources...) builds lib/plateau/plateau_<name>.so, linked with
# libplateau_core.so. The version script keeps every symbol but the entry point
# plateau_module_<name> local, so a module's implementations never clash with the functions of
# the program that load it (those call into the module) and its calls bind inside it.
add_custom_target(plateau_modules)
set(PLATEAU_MODULE_DIR ${CMAKE_BINARY_DIR}/lib/plateau)

function(plateau_add_module name)
  add_library(plateau_module_${name} MODULE ${ARGN})
  set_target_properties(plateau_module_${name} PROPERTIES
    OUTPUT_NAME plateau_${name} PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY ${PLATEAU_MODULE_DIR})
  target_link_libraries(plateau_module_${name} PRIVATE plateau_core plateau_compile_options)
  target_link_options(plateau_module_${name} PRIVATE
    "-Wl,--version-script=${PROJECT_SOURCE_DIR}/cmake/plateau_module.map")
  # Every symbol resolved at link time, except in a sanitizer build: clang links the sanitizer
  # runtime into executables only, so a module's __asan_* references resolve when it is loaded.
  if(NOT PLATEAU_SANITIZE)
    target_link_options(plateau_module_${name} PRIVATE -Wl,--no-undefined)
  endif()
  set_property(TARGET plateau_module_${name} APPEND PROPERTY LINK_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/plateau_module.map)
  add_dependencies(plateau_modules plateau_module_${name})
endfunction()
