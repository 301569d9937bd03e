# libFuzzer targets (FLURRY_FUZZ, clang only): each of flurry's readers of a file a user or a
# farm hands it, fed arbitrary bytes: the scene loader, the image reader of `flurry compare`, the
# command line, checkpoints, bake manifests, chunk records, regression suites and fonts. The
# libraries they link are built with the same sanitizers (the top-level CMakeLists.txt), so a
# bug deep in a loader is caught where it happens. Run them with `./flurry fuzz`;
# docs/reliability.md says how.
function(flurry_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} flurry_warnings)
  # fuzzer (not fuzzer-no-link): libFuzzer's main() drives LLVMFuzzerTestOneInput.
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

flurry_fuzz_target(fuzz_scene flurry_scene)
flurry_fuzz_target(fuzz_png flurry_media)
flurry_fuzz_target(fuzz_cli flurry_cli)
flurry_fuzz_target(fuzz_checkpoint flurry_scene flurry_sim flurry_draw_list)
# The scene its seeds were saved from (they hold its hash).
target_compile_definitions(fuzz_checkpoint PRIVATE
                           FLURRY_FUZZ_SCENE="${CMAKE_CURRENT_SOURCE_DIR}/checkpoint_scene.toml")
flurry_fuzz_target(fuzz_manifest flurry_bake)
flurry_fuzz_target(fuzz_chunk flurry_bake)
flurry_fuzz_target(fuzz_suite flurry_regress)
flurry_fuzz_target(fuzz_font flurry_render)
