# Warning and ISA flags for project targets (never applied to third-party code).

add_library(plateau_compile_options INTERFACE)
target_compile_options(plateau_compile_options INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic>
  $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<CXX_COMPILER_ID:GNU>>:-Wshadow=local -Wno-psabi>)
if(PLATEAU_WARNINGS_AS_ERRORS)
  target_compile_options(plateau_compile_options INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-Werror>)
endif()

# ISA selection. 'auto' uses x86-64-v3 (AVX2 + FMA) only when the configuring CPU has it, so a
# build never produces instructions the machine it was built on cannot run.
set(_arch_flag "")
if(PLATEAU_ARCH STREQUAL "auto")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    try_run(_cpu_run _cpu_compile
      SOURCE_FROM_CONTENT cpu_check.cpp
      "int main(){ __builtin_cpu_init(); return (__builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\")) ? 0 : 1; }"
      NO_CACHE)
    if(_cpu_compile AND _cpu_run EQUAL 0)
      set(_arch_flag "-march=x86-64-v3")
    endif()
  endif()
elseif(PLATEAU_ARCH STREQUAL "native")
  set(_arch_flag "-march=native")
elseif(NOT PLATEAU_ARCH STREQUAL "baseline")
  set(_arch_flag "-march=${PLATEAU_ARCH}")
endif()
if(_arch_flag)
  target_compile_options(plateau_compile_options INTERFACE $<$<COMPILE_LANGUAGE:CXX>:${_arch_flag}>)
endif()
message(STATUS "Plateau: ISA flags '${_arch_flag}' (PLATEAU_ARCH=${PLATEAU_ARCH})")
set(PLATEAU_ARCH_FLAGS "${_arch_flag}" CACHE INTERNAL "")

# Sanitizers (scripts/run-sanitizers.sh: clang, address + undefined) for all code of the project,
# tests included; undefined behaviour is fatal, so a test that triggers it fails.
if(PLATEAU_SANITIZE)
  add_compile_options(-fsanitize=${PLATEAU_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${PLATEAU_SANITIZE})
  message(STATUS "Plateau: sanitizers ${PLATEAU_SANITIZE}")
endif()
