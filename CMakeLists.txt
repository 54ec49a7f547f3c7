cmake_minimum_required(VERSION 3.25)
project(sempp VERSION 0.1.0 DESCRIPTION "SEM++: the subcellular element model of Milde et al. (2014)" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SEMPP_BUILD_TESTS "Build the test suite" ON)
option(SEMPP_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(SEMPP_NATIVE "Tune for the build machine's CPU (-march=native)" ON)
option(SEMPP_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SemppOptions)

# Dependencies: Debian packages only (scripts/install-deps installs them).
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_subdirectory(src)
add_subdirectory(apps)

if(SEMPP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SEMPP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
