# Scene files (TOML, toml++) to sim::Model and render::View; kept out of sim/ so the physics
# links Eigen only.
add_library(flurry_scene STATIC cloth_sheet.cpp scene_emitters.cpp scene_loader.cpp model_overrides.cpp clip_checks.cpp
                                scene_trails.cpp scene_view.cpp)
flurry_include_root(flurry_scene scene)
target_link_libraries(flurry_scene PUBLIC flurry_sim flurry_view PRIVATE flurry_io PkgConfig::TOMLPP
                                                                         flurry_warnings)
