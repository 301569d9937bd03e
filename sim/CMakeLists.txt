# The physics library: links Eigen and nothing else (no GL, no FFmpeg, no file formats; base/ is
# flurry's header-only error type).
add_library(flurry_sim STATIC
  method.cpp
  forces.cpp
  kernels.cpp
  springs.cpp
  system.cpp
  integrators.cpp
  simulation.cpp
  validate.cpp
  moving_blocks.cpp
  state_io.cpp
  checkpoint.cpp
  draw.cpp
  memory.cpp
  clip_bounds.cpp
  lifecycle.cpp
  trails.cpp
  local_global.cpp
  local_global_lbfgs.cpp
  local_global_contact.cpp
  multigrid.cpp
  newton_springs.cpp
  parallel.cpp)
flurry_include_root(flurry_sim sim)
find_package(Threads REQUIRED)
target_link_libraries(flurry_sim PUBLIC flurry_base Eigen3::Eigen Threads::Threads PRIVATE flurry_warnings)

# The draw list alone (plain data, no model, no forces): what render/ may see of sim/.
add_library(flurry_draw_list INTERFACE)
flurry_include_root(flurry_draw_list sim HEADERS draw_list.h)
