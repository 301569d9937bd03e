# The flurry command: wires the libraries into subcommands, nothing more. The commands are a
# library of their own so that the fuzz targets (fuzz/) parse the same command line.
add_library(flurry_cli STATIC app.cpp validators.cpp sim_command.cpp render_command.cpp
                              encode_command.cpp compare_command.cpp encode_options.cpp
                              interrupt.cpp
                              bench_command.cpp regress_command.cpp
                              bake_command.cpp)
# `flurry farm` (docs/farm.md): the options; the plans, scripts and status are farm/'s.
target_sources(flurry_cli PRIVATE farm_command.cpp)
flurry_include_root(flurry_cli cli)
target_link_libraries(flurry_cli PUBLIC flurry_scene flurry_render flurry_study flurry_io flurry_json flurry_sim flurry_regress flurry_bake flurry_pipeline flurry_farm
                                        CLI11::CLI11 flurry_warnings)
target_compile_definitions(flurry_cli PRIVATE FLURRY_VERSION="${PROJECT_VERSION}")

add_executable(flurry main.cpp)
target_link_libraries(flurry PRIVATE flurry_cli flurry_warnings)
