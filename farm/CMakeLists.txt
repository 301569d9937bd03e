# `flurry farm` (docs/farm.md) below the command: the plan of a clip or a sweep and OUT/farm.json,
# the Slurm batch scripts, the status of the jobs read from their files, and a sweep's gather.
# Functions return data and Errors; the command prints them and picks the exit code.
add_library(flurry_farm STATIC plan.cpp plan_json.cpp scripts.cpp sweep.cpp status.cpp
                               status_clip.cpp gather.cpp)
flurry_include_root(flurry_farm farm)
target_link_libraries(flurry_farm PUBLIC flurry_base
                      PRIVATE flurry_pipeline flurry_bake flurry_scene flurry_sim flurry_io
                              flurry_json PkgConfig::TOMLPP flurry_warnings)
