# Warnings, CPU tuning, sanitizers and ccache, applied through the interface target sempp_options.
add_library(sempp_options INTERFACE)
target_compile_options(sempp_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)
if(SEMPP_NATIVE)
  target_compile_options(sempp_options INTERFACE -march=native)
endif()
if(SEMPP_SANITIZE)
  target_compile_options(sempp_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(sempp_options INTERFACE -fsanitize=address,undefined)
endif()

if(SEMPP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SEMPP_FUZZ needs clang (the `fuzz` preset uses clang++-14)")
  endif()
  target_compile_options(sempp_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(sempp_options INTERFACE -fsanitize=address,undefined)
endif()

if(SEMPP_TSAN)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SEMPP_TSAN needs clang with libomp (GCC's libgomp is not instrumented)")
  endif()
  target_compile_options(sempp_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(sempp_options INTERFACE -fsanitize=thread)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()
