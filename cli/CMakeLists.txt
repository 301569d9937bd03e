# The flurry command: wires the libraries into subcommands, nothing more. The commands are a
# library of their own so that the fuzz targets (fuzz/) parse the same command line.
add_library(flurry_cli STATIC app.cpp validators.cpp sim_command.cpp render_command.cpp
                              encode_command.cpp compare_command.cpp encode_options.cpp
                              interrupt.cpp
                              bench_command.cpp regress_command.cpp
                              bake_command.cpp)
# `flurry farm` (docs/farm.md): Slurm batch scripts, their status, a sweep's gather.
target_sources(flurry_cli PRIVATE farm_command.cpp farm_plan.cpp farm_json.cpp farm_scripts.cpp
                                  farm_sweep.cpp farm_status.cpp farm_status_clip.cpp
                                  farm_gather.cpp)
flurry_include_root(flurry_cli cli)
target_link_libraries(flurry_cli PUBLIC flurry_scene flurry_render flurry_study flurry_io flurry_json flurry_sim flurry_regress flurry_bake flurry_pipeline
                                        CLI11::CLI11 flurry_warnings)
target_link_libraries(flurry_cli PRIVATE PkgConfig::TOMLPP)  # the sweep file
target_compile_definitions(flurry_cli PRIVATE FLURRY_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools"
                                            FLURRY_VERSION="${PROJECT_VERSION}")

add_executable(flurry main.cpp)
target_link_libraries(flurry PRIVATE flurry_cli flurry_warnings)
