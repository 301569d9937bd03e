add_executable(sim_throughput sim_throughput.cpp)
target_link_libraries(sim_throughput PRIVATE flurry_sim flurry_scene benchmark::benchmark flurry_warnings)
target_compile_definitions(sim_throughput PRIVATE FLURRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(render_frame render_frame.cpp)
target_link_libraries(render_frame PRIVATE flurry_render flurry_scene flurry_sim benchmark::benchmark
                                           flurry_warnings)
target_compile_definitions(render_frame PRIVATE FLURRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(integrators integrators.cpp)
target_link_libraries(integrators PRIVATE flurry_sim flurry_scene Boost::headers benchmark::benchmark
                                          flurry_warnings)

add_executable(cloth cloth.cpp)
target_link_libraries(cloth PRIVATE flurry_sim flurry_scene benchmark::benchmark flurry_warnings)

# Bullet 3.24's btSoftBody next to flurry's cloth (issue 19). Only this benchmark links Bullet:
# sim/ stays Eigen only. Required: a missing libbullet-dev stops the configure with the package's
# name (./flurry installs it). An imported target's include directories are SYSTEM, so Bullet's
# own warnings stay out of -Wall -Wextra.
pkg_check_modules(BULLET IMPORTED_TARGET bullet>=3.24)
if(NOT BULLET_FOUND)
  message(FATAL_ERROR "bench/bullet_cloth needs Bullet >= 3.24 (bullet.pc): on Debian 12, "
                      "apt-get install libbullet-dev (./flurry installs it)")
endif()
add_executable(bullet_cloth bullet_cloth.cpp)
target_link_libraries(bullet_cloth PRIVATE flurry_sim flurry_scene PkgConfig::BULLET
                                           benchmark::benchmark flurry_warnings)

# Benchmarks that run the flurry binary as a child, next to the same work done in-process.
function(flurry_binary_bench name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE flurry_render flurry_scene flurry_sim benchmark::benchmark
                                        flurry_warnings)
  target_compile_definitions(${name} PRIVATE FLURRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             FLURRY_BINARY="$<TARGET_FILE:flurry>")
  add_dependencies(${name} flurry)
endfunction()
flurry_binary_bench(pipeline)
flurry_binary_bench(regress_suite)
target_link_libraries(regress_suite PRIVATE flurry_pipeline)  # the render's plan and camera
