# Scene files to sim::Model (TOML); kept out of sim/ so the physics links Eigen only.
add_library(flurry_scene STATIC scene_loader.cpp scene_view.cpp)

# Accuracy and stability studies (Boost.Odeint, header-only, for the reference solutions).
add_library(flurry_study STATIC accuracy.cpp)
target_include_directories(flurry_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flurry_study PUBLIC flurry_sim PRIVATE Boost::headers flurry_warnings)
target_include_directories(flurry_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flurry_scene PUBLIC flurry_sim PRIVATE PkgConfig::TOMLPP flurry_warnings)

add_executable(flurry main.cpp sim_command.cpp render_command.cpp encode_command.cpp compare_command.cpp
                      encode_options.cpp frame_pipeline.cpp simulation_feed.cpp progress.cpp interrupt.cpp
                      bench_command.cpp auto_method.cpp)
target_link_libraries(flurry PRIVATE flurry_scene flurry_render flurry_study flurry_sim CLI11::CLI11
                                     flurry_warnings)
target_compile_definitions(flurry PRIVATE FLURRY_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
