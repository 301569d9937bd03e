# The physics library: links Eigen and nothing else (no GL, no FFmpeg, no file formats).
add_library(flurry_sim STATIC
  method.cpp
  forces.cpp
  kernels.cpp
  springs.cpp
  system.cpp
  integrators.cpp
  simulation.cpp
  draw_list.cpp
  lifecycle.cpp
  local_global.cpp
  parallel.cpp)
target_include_directories(flurry_sim PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(flurry_sim PUBLIC Eigen3::Eigen Threads::Threads PRIVATE flurry_warnings)
