# Accuracy, stability and cloth studies (`flurry bench`) with their CSV and JSON files and charts
# (tools/plot_bench.py), and the automatic choice of method and dt (Boost.Odeint, header-only,
# for the reference solutions).
add_library(flurry_study STATIC accuracy.cpp auto_method.cpp accuracy_bench.cpp
                                cloth_bench.cpp cloth_bench_study.cpp outputs.cpp)
flurry_include_root(flurry_study study)
target_link_libraries(flurry_study PUBLIC flurry_sim PRIVATE flurry_io flurry_json Boost::headers
                                                        flurry_warnings)
target_compile_definitions(flurry_study PRIVATE FLURRY_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
