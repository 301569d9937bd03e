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

add_executable(pipeline pipeline.cpp)
target_link_libraries(pipeline PRIVATE flurry_render flurry_scene flurry_sim benchmark::benchmark
                                       flurry_warnings)
target_compile_definitions(pipeline PRIVATE FLURRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                            FLURRY_BINARY="$<TARGET_FILE:flurry>")
add_dependencies(pipeline flurry)

add_executable(regress_suite regress_suite.cpp)
target_link_libraries(regress_suite PRIVATE flurry_render flurry_scene flurry_sim benchmark::benchmark
                                            flurry_warnings)
target_compile_definitions(regress_suite PRIVATE FLURRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 FLURRY_BINARY="$<TARGET_FILE:flurry>")
add_dependencies(regress_suite flurry)
