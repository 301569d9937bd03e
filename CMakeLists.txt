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
option(FLURRY_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; sanitizes every target)" OFF)

# Warnings and floating-point rules live in one INTERFACE target that every flurry target links.
# -ffp-contract=off keeps a*b+c from being fused into an FMA on some builds and not others: the
# determinism hashes must not depend on the compiler's mood. Never -ffast-math.
add_library(flurry_warnings INTERFACE)
# -Werror=switch: a switch over an enum (methods, error kinds) that misses a case is a compile
# error, not a silent fallback; flurry's switches have no default for that reason.
target_compile_options(flurry_warnings INTERFACE -Wall -Wextra -Werror=switch -ffp-contract=off)
if(FLURRY_NATIVE)
  target_compile_options(flurry_warnings INTERFACE -march=native)
endif()
# The sanitizer lane also runs the asserts (programmer errors: a model that breaks an invariant
# of sim/validate.h, an index out of range): -UNDEBUG after the Release flags' -DNDEBUG.
if(FLURRY_SANITIZE)
  target_compile_options(flurry_warnings INTERFACE -fsanitize=address,undefined
                                                   -fno-omit-frame-pointer -fno-sanitize-recover=all
                                                   -UNDEBUG)
  target_link_options(flurry_warnings INTERFACE -fsanitize=address,undefined)
endif()
# The fuzz build instruments every flurry library for coverage (fuzzer-no-link) and sanitizes it;
# float-cast-overflow is named because GCC's UBSan lacks it and a float-to-size_t cast is how a
# size limit in the scene loader was bypassed (issue 18).
if(FLURRY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FLURRY_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  if(FLURRY_SANITIZE)
    message(FATAL_ERROR "FLURRY_FUZZ already sanitizes; leave FLURRY_SANITIZE off")
  endif()
  set(fuzz_sanitizers address,undefined,float-cast-overflow)
  target_compile_options(flurry_warnings INTERFACE -fsanitize=fuzzer-no-link,${fuzz_sanitizers}
                          -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(flurry_warnings INTERFACE -fsanitize=${fuzz_sanitizers})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only: Odeint for the accuracy reference
# FFmpeg's libraries: video encoding in media/, decoding back in tests/ (support/video_probe.h).
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET GLOBAL libavformat libavcodec libavfilter
                  libswscale libavutil)

# Each library sees only the headers of what it links: its folder is reachable through an include
# root of its own (a folder in the build tree holding a link to it, or to the few headers it
# exports), never through the repository root, so an undeclared dependency fails to compile.
#   flurry_include_root(target folder [HEADERS h...])
function(flurry_include_root target folder)
  cmake_parse_arguments(arg "" "" "HEADERS" ${ARGN})
  set(root ${PROJECT_BINARY_DIR}/include/${target})
  if(arg_HEADERS)
    file(MAKE_DIRECTORY ${root}/${folder})
    foreach(header IN LISTS arg_HEADERS)
      file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder}/${header} ${root}/${folder}/${header} SYMBOLIC)
    endforeach()
  else()
    file(MAKE_DIRECTORY ${root})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
  endif()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${target} INTERFACE ${root})
  else()
    target_include_directories(${target} PUBLIC ${root})
  endif()
endfunction()

add_subdirectory(base)
add_subdirectory(sim)
add_subdirectory(io)
add_subdirectory(json)
add_subdirectory(media)
add_subdirectory(render)
add_subdirectory(scene)
add_subdirectory(study)
add_subdirectory(bake)
add_subdirectory(regress)
add_subdirectory(pipeline)
add_subdirectory(farm)
add_subdirectory(cli)
if(FLURRY_FUZZ)
  add_subdirectory(fuzz)
endif()

if(PROJECT_IS_TOP_LEVEL)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
