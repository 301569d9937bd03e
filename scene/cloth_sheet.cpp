#include "scene/cloth_sheet.h"

#include <cassert>
#include <cstdio>

#include "scene/scene_loader.h"

namespace flurry::scene {

sim::Model clothSheet(int n) {
  char text[1024];
  std::snprintf(text, sizeof text, R"(dimension = 3
dt = 0.0166666666666667
method = "implicit_euler"
[[grid]]
origin = [-1.0, 0.5, 0.0]
spacing = [%.9g, %.9g, 0.0]
counts = [%d, %d, 1]
mass = %.9g
structural = 2000.0
shear = 500.0
bend = 50.0
spring_damping = 0.02
pin = "top"
[[force]]
type = "gravity"
[[force]]
type = "drag"
coefficient = 0.0005
)",
                2.0 / (n - 1), 2.0 / (n - 1), n, n, 4.096 / (n * n));  // 4.1 kg of cloth in all
  auto r = loadSceneString(text, "cloth");
  assert(r && "the sheet's text is fixed: it always loads");
  return r->model;
}

}  // namespace flurry::scene
