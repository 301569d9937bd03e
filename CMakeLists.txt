cmake_minimum_required(VERSION 3.25)
project(flurry VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FLURRY_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(FLURRY_NATIVE "Optimise for the build machine (-march=native)" OFF)

# Warnings and floating-point rules live in one INTERFACE target that every flurry target links.
# -ffp-contract=off keeps a*b+c from being fused into an FMA on some builds and not others: the
# determinism hashes must not depend on the compiler's mood. Never -ffast-math.
add_library(flurry_warnings INTERFACE)
target_compile_options(flurry_warnings INTERFACE -Wall -Wextra -ffp-contract=off)
if(FLURRY_NATIVE)
  target_compile_options(flurry_warnings INTERFACE -march=native)
endif()
if(FLURRY_SANITIZE)
  target_compile_options(flurry_warnings INTERFACE -fsanitize=address,undefined
                                                   -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(flurry_warnings INTERFACE -fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only: Odeint for the accuracy reference
# FFmpeg's libraries: video encoding in render/, decoding back in tests/video/.
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET GLOBAL libavformat libavcodec libavfilter
                  libswscale libavutil)

add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(cli)

if(PROJECT_IS_TOP_LEVEL)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
