# libFuzzer targets (FLURRY_FUZZ, clang only): the scene loader, the image reader of `flurry
# compare` and the command line, each fed arbitrary bytes. The libraries they link are built
# with the same sanitizers (the top-level CMakeLists.txt), so a bug deep in a loader is caught
# where it happens. Run them with `./flurry fuzz`; docs/reliability.md says how.
function(flurry_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} flurry_warnings)
  # fuzzer (not fuzzer-no-link): libFuzzer's main() drives LLVMFuzzerTestOneInput.
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

flurry_fuzz_target(fuzz_scene flurry_scene)
flurry_fuzz_target(fuzz_png flurry_render)
flurry_fuzz_target(fuzz_cli flurry_cli)
