# Accuracy and stability studies and the automatic choice of method and dt (Boost.Odeint,
# header-only, for the reference solutions), and the charts of their files (tools/plot_bench.py).
add_library(flurry_study STATIC accuracy.cpp auto_method.cpp cloth_bench.cpp charts.cpp)
flurry_include_root(flurry_study study)
target_link_libraries(flurry_study PUBLIC flurry_sim PRIVATE flurry_io flurry_json Boost::headers
                                                        flurry_warnings)
target_compile_definitions(flurry_study PRIVATE FLURRY_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
