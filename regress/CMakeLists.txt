# Regression suites (flurry regress): the suite file, goldens and their sidecars, the verdicts,
# SSIM, the judging of drawn frames and the reports. Plain CPU code on images: pipeline/ draws the
# frames (pipeline/regress_frames.h), and the tests use this library without GL. Sees the scene
# loader's table reader for the suite's errors.
add_library(flurry_regress STATIC ssim.cpp suite.cpp golden.cpp verdict.cpp judge.cpp report.cpp
                                  report_html.cpp report_junit.cpp)
flurry_include_root(flurry_regress regress)
target_link_libraries(flurry_regress PUBLIC flurry_media flurry_json flurry_base
                      PRIVATE flurry_scene flurry_io PkgConfig::TOMLPP flurry_warnings)
