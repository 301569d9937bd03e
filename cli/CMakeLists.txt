# The flurry command: wires the libraries into subcommands, nothing more. The commands are a
# library of their own so that the fuzz targets (fuzz/) parse the same command line.
add_library(flurry_cli STATIC app.cpp validators.cpp sim_command.cpp render_command.cpp
                              encode_command.cpp compare_command.cpp encode_options.cpp
                              interrupt.cpp
                              bench_command.cpp regress_command.cpp
                              bake_command.cpp version.cpp)
# `flurry farm` (docs/farm.md): the options; the plans, scripts and status are farm/'s.
target_sources(flurry_cli PRIVATE farm_command.cpp)
flurry_include_root(flurry_cli cli)
target_link_libraries(flurry_cli PUBLIC flurry_scene flurry_render flurry_study flurry_io flurry_json flurry_sim flurry_regress flurry_bake flurry_pipeline flurry_farm
                                        CLI11::CLI11 PkgConfig::FFMPEG flurry_warnings)
target_compile_definitions(flurry_cli PRIVATE FLURRY_VERSION="${PROJECT_VERSION}")

# `flurry --version`'s commit, read at configure time: a tarball or a copy without git says
# "unknown" instead of failing. Configure runs again when the checkout's HEAD log changes (every
# commit, checkout or reset), and only version.cpp sees the definition, so only it recompiles.
# (A build-time generated header would be exact for uncommitted changes too, at the price of a
# step in every build.)
set(flurry_git_commit unknown)
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE commit
                  RESULT_VARIABLE failed OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --absolute-git-dir
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE git_dir
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT failed AND commit)
    set(flurry_git_commit ${commit})
  endif()
  if(git_dir AND EXISTS ${git_dir}/logs/HEAD)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${git_dir}/logs/HEAD)
  endif()
endif()
set_source_files_properties(version.cpp PROPERTIES
                            COMPILE_DEFINITIONS FLURRY_GIT_COMMIT="${flurry_git_commit}")

add_executable(flurry main.cpp)
target_link_libraries(flurry PRIVATE flurry_cli flurry_warnings)

# `cmake --install build --prefix P`: the command (its shaders are compiled in), its docs, a man
# page made from its help at install time (cli/man_page.cmake) and bash completion.
include(GNUInstallDirs)
install(TARGETS flurry RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES flurry-completion.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME flurry)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(CODE "
  execute_process(COMMAND \"${CMAKE_COMMAND}\" -DFLURRY=$<TARGET_FILE:flurry>
                          \"-DOUT=\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_MANDIR}/man1/flurry.1\"
                          -DVERSION=${PROJECT_VERSION} -P \"${CMAKE_CURRENT_SOURCE_DIR}/man_page.cmake\"
                  RESULT_VARIABLE failed)
  if(failed)
    message(FATAL_ERROR \"flurry's man page could not be made\")
  endif()
  message(STATUS \"Installing: \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_MANDIR}/man1/flurry.1\")
")
