# The folders mirror the libraries: tests/scene/ tests scene/, tests/media/ tests media/, and
# tests/cli/ the `flurry` command run end to end, so a library's tests are beside its name. The
# executables and their labels (physics, cli, pixels, video, farm) group them by what they need,
# for `ctest -L`: one executable may take sources from several folders. tests/support/ holds the
# shared helpers; data stays where the tests name it (tests/render/golden/, scenes/, goldens.toml).
include(GoogleTest)

# Sanitizer builds: ignore the GL drivers' own process-lifetime allocations (tests/lsan.supp).
set(test_environment "")
if(FLURRY_SANITIZE)
  set(test_environment "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endif()

# Physics: no GL, no file formats beyond the scene loader for the seed scenes.
add_executable(flurry_physics_tests
  sim/seed_test.cpp
  sim/closed_form_test.cpp
  sim/convergence_test.cpp
  sim/method_traits_test.cpp
  sim/stability_test.cpp
  sim/forces_test.cpp
  sim/determinism_test.cpp
  study/accuracy_test.cpp
  sim/emitter_test.cpp
  sim/cloth_test.cpp
  sim/local_global_test.cpp
  sim/multigrid_test.cpp
  sim/fireworks_test.cpp
  sim/draw_list_test.cpp
  sim/kernels_test.cpp
  sim/checkpoint_test.cpp
  sim/trail_test.cpp
  sim/demo_scene_test.cpp
  sim/validate_test.cpp)
target_link_libraries(flurry_physics_tests PRIVATE flurry_sim flurry_scene flurry_camera flurry_study GTest::gtest_main
                                                   flurry_warnings)
target_compile_definitions(flurry_physics_tests PRIVATE FLURRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(flurry_physics_tests PROPERTIES LABELS physics ENVIRONMENT "${test_environment}")

# Scene files and the command line: bad input, exit codes, outputs never half-written.
add_executable(flurry_cli_tests scene/scene_loader_test.cpp cli/sim_command_test.cpp
                                cli/bench_command_test.cpp cli/command_line_test.cpp
                                cli/help_test.cpp cli/install_test.cpp
                                pipeline/overlays_test.cpp bake/bake_command_test.cpp
                                io/output_file_test.cpp cli/architecture_doc_test.cpp
                                pipeline/clip_preparation_test.cpp pipeline/framing_test.cpp)
target_include_directories(flurry_cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flurry_cli_tests PRIVATE flurry_cli flurry_scene flurry_json GTest::gtest_main
                                               flurry_warnings)
target_compile_definitions(flurry_cli_tests PRIVATE FLURRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                    FLURRY_BINARY="$<TARGET_FILE:flurry>"
                                                    FLURRY_BUILD_DIR="${PROJECT_BINARY_DIR}"
                                                    FLURRY_SANITIZED=$<BOOL:${FLURRY_SANITIZE}>)
add_dependencies(flurry_cli_tests flurry)
gtest_discover_tests(flurry_cli_tests PROPERTIES LABELS cli ENVIRONMENT "${test_environment}")

# Pixels: own executable and label, as Magnum's *GLTest. Needs a GL context (OSMesa or EGL);
# without one every test fails and says why.
add_executable(flurry_pixel_tests render/analytic_test.cpp render/golden_test.cpp render/bloom_test.cpp
                                  cli/render_command_test.cpp media/compare_test.cpp
                                  render/text_test.cpp bake/bake_render_test.cpp
                                  pipeline/tile_layout_test.cpp)
target_include_directories(flurry_pixel_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flurry_pixel_tests PRIVATE flurry_pipeline flurry_render flurry_scene flurry_sim
                                                 GTest::gtest_main flurry_warnings)
target_compile_definitions(flurry_pixel_tests PRIVATE FLURRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                      FLURRY_BINARY="$<TARGET_FILE:flurry>")
add_dependencies(flurry_pixel_tests flurry)
gtest_discover_tests(flurry_pixel_tests PROPERTIES LABELS pixels ENVIRONMENT "${test_environment}")

# Regression suites: the suite file, verdicts, SSIM, sidecars and reports, no GL; then
# `flurry regress` end to end (its binary makes the GL context), and the project's own goldens
# as a suite run by the command it ships (tests/render/goldens.toml).
add_executable(flurry_regress_tests regress/suite_test.cpp regress/ssim_test.cpp
                                    regress/verdict_test.cpp regress/report_test.cpp)
target_include_directories(flurry_regress_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(flurry_regress_tests PRIVATE FLURRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(flurry_regress_tests PRIVATE flurry_regress GTest::gtest_main flurry_warnings)
gtest_discover_tests(flurry_regress_tests PROPERTIES LABELS cli ENVIRONMENT "${test_environment}")

add_executable(flurry_regress_command_tests cli/regress_command_test.cpp)
target_include_directories(flurry_regress_command_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flurry_regress_command_tests PRIVATE flurry_regress GTest::gtest_main
                                                           flurry_warnings)
target_compile_definitions(flurry_regress_command_tests PRIVATE FLURRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                                FLURRY_BINARY="$<TARGET_FILE:flurry>")
add_dependencies(flurry_regress_command_tests flurry)
gtest_discover_tests(flurry_regress_command_tests PROPERTIES LABELS pixels
                     ENVIRONMENT "${test_environment}")

add_test(NAME Regress.ProjectGoldens
         COMMAND flurry regress ${CMAKE_CURRENT_SOURCE_DIR}/render/goldens.toml --report
                 ${PROJECT_BINARY_DIR}/regress/goldens -q)
set_tests_properties(Regress.ProjectGoldens PROPERTIES LABELS pixels
                                                       ENVIRONMENT "${test_environment}")

# Camera maths, point ordering and the settled-layer policy, no GL: the CPU code of the pixel path
# (flurry_camera), with the scene loader and the physics for the draw lists. (The demo scenes'
# framing is tests/pipeline/framing_test.cpp, through the render's own plan.)
add_executable(flurry_camera_tests render/camera_test.cpp render/settled_layer_test.cpp)
target_link_libraries(flurry_camera_tests PRIVATE flurry_camera flurry_scene flurry_sim
                                                  GTest::gtest_main flurry_warnings)
target_compile_definitions(flurry_camera_tests PRIVATE FLURRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(flurry_camera_tests PROPERTIES LABELS pixels ENVIRONMENT "${test_environment}")

# Video: encode with media::VideoEncoder and `flurry render/encode`, decode back with FFmpeg.
add_executable(flurry_video_tests media/encoder_test.cpp media/transparent_video_test.cpp
                                  cli/video_command_test.cpp pipeline/draft_flakes_test.cpp
                                  render/snow_horizon_test.cpp)
target_include_directories(flurry_video_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flurry_video_tests PRIVATE flurry_media PkgConfig::FFMPEG GTest::gtest_main
                                                 flurry_warnings)
target_compile_definitions(flurry_video_tests PRIVATE FLURRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                      FLURRY_SANITIZED=$<BOOL:${FLURRY_SANITIZE}>
                                                      FLURRY_BINARY="$<TARGET_FILE:flurry>")
add_dependencies(flurry_video_tests flurry)
gtest_discover_tests(flurry_video_tests PROPERTIES LABELS video ENVIRONMENT "${test_environment}")

# Layering: a library sees only the headers of what it links (flurry_include_root). Each probe is
# compiled as a user of one library would be; the forbidden ones must fail, their controls pass.
# They build the probe through the build tool, one at a time (RESOURCE_LOCK: one build tree).
function(flurry_layering_probe name links expect_failure)
  add_library(layering_${name} OBJECT EXCLUDE_FROM_ALL layering/${name}.cpp)
  target_link_libraries(layering_${name} PRIVATE ${links})
  add_test(NAME Layering.${name}
           COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target layering_${name})
  set_tests_properties(Layering.${name} PROPERTIES WILL_FAIL ${expect_failure} LABELS cli
                                                   RESOURCE_LOCK build_tree)
endfunction()
flurry_layering_probe(render_sees_model flurry_render TRUE)
flurry_layering_probe(render_sees_draw_list flurry_render FALSE)
flurry_layering_probe(scene_sees_renderer flurry_scene TRUE)
flurry_layering_probe(scene_sees_view flurry_scene FALSE)
flurry_layering_probe(sim_sees_io flurry_sim TRUE)
flurry_layering_probe(sim_sees_scene flurry_sim TRUE)
flurry_layering_probe(regress_sees_renderer flurry_regress TRUE)
flurry_layering_probe(regress_sees_media flurry_regress FALSE)
flurry_layering_probe(media_sees_renderer flurry_media TRUE)

# The chart script takes the method names from the files it reads. Debian's python3, which has
# python3-matplotlib (./flurry installs both).
add_test(NAME Tools.PlotBenchDrawsEveryMethodItsFilesName
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/plot_bench_test.py
                 ${PROJECT_SOURCE_DIR}/tools)
set_tests_properties(Tools.PlotBenchDrawsEveryMethodItsFilesName PROPERTIES LABELS cli)

# The farm's plans, scripts and errors, no cluster (label cli, with the other command tests).
target_sources(flurry_cli_tests PRIVATE farm/farm_command_test.cpp)

# The farm: `flurry farm` on a real single-node Slurm that each test starts from Debian's
# packages (./flurry installs them) in a temporary folder, on free ports, and stops by the
# daemons' process ids (tests/farm/slurm_cluster.py). The daemons run as root (SlurmUser=root);
# as another user the tests exit 77, which ctest reports as skipped, never as passed. One at a
# time: each takes both CPUs of its node.
function(flurry_farm_test name script)
  add_test(NAME Farm.${name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/farm/${script}
                   $<TARGET_FILE:flurry> ${PROJECT_SOURCE_DIR})
  set_tests_properties(Farm.${name} PROPERTIES LABELS farm TIMEOUT 120 SKIP_RETURN_CODE 77
                                               RESOURCE_LOCK slurm
                                               ENVIRONMENT "${test_environment}")
endfunction()
flurry_farm_test(ClipThroughSlurmMatchesOneMachine clip_test.py)
flurry_farm_test(SweepGathersEveryRun sweep_test.py)

# Fonts and plots on the CPU, no GL: a bad [render] font is refused before stb_truetype reads it,
# a plot is checked against its frame and drawn in bounded time, its ink, labels and stacking
# legible (issue 30).
add_executable(flurry_text_tests render/font_test.cpp render/plot_test.cpp
                                 render/plot_legibility_test.cpp)
target_include_directories(flurry_text_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flurry_text_tests PRIVATE flurry_render flurry_scene GTest::gtest_main
                                                flurry_warnings)
target_compile_definitions(flurry_text_tests PRIVATE FLURRY_BINARY="$<TARGET_FILE:flurry>"
                                                     FLURRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(flurry_text_tests flurry)
gtest_discover_tests(flurry_text_tests PROPERTIES LABELS pixels ENVIRONMENT "${test_environment}")
