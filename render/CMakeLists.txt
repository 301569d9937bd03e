# GL context and drawing; frames are media::Image (media/). Sees the draw list
# (sim/draw_list.h, plain data) and nothing else of sim/: never forces.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)

# Embed shaders/*.{vert,geom,frag} as string constants so the binary runs from any folder.
set(shader_names points.vert points.frag tent.frag sprites.frag lines.vert lines.frag triangles.vert triangles.frag background.vert background.frag
                 layer.frag scenery.frag)
set(shader_cpp "// Generated from shaders/ by render/CMakeLists.txt. Do not edit.\n")
string(APPEND shader_cpp "namespace flurry::render::shaders {\n")
foreach(name IN LISTS shader_names)
  set(path ${PROJECT_SOURCE_DIR}/shaders/${name})
  file(READ ${path} source)
  string(MAKE_C_IDENTIFIER ${name} id)
  string(APPEND shader_cpp "extern const char* const ${id};\n")
  string(APPEND shader_cpp "const char* const ${id} = R\"glsl(${source})glsl\";\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${path})
endforeach()
string(APPEND shader_cpp "}  // namespace flurry::render::shaders\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/shaders.cpp.new "${shader_cpp}")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/shaders.cpp.new ${CMAKE_CURRENT_BINARY_DIR}/shaders.cpp
               COPYONLY)

# Camera maths, point ordering and the settled-layer policy: plain CPU code the renderer uses,
# testable without GL.
add_library(flurry_camera STATIC camera.cpp point_order.cpp settled_layer.cpp bloom.cpp)
flurry_include_root(flurry_camera render HEADERS camera.h point_order.h settled_layer.h bloom.h)
target_link_libraries(flurry_camera PUBLIC flurry_view flurry_draw_list Eigen3::Eigen
                      PRIVATE flurry_warnings)

add_library(flurry_render STATIC
  gl_functions.cpp
  context.cpp
  context_osmesa.cpp
  context_egl.cpp
  gl_object.cpp
  renderer.cpp
  renderer_layer.cpp
  text.cpp
  truetype_check.cpp
  plot.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shaders.cpp)
flurry_include_root(flurry_render render)
target_link_libraries(flurry_render PUBLIC flurry_camera flurry_draw_list flurry_view flurry_media
                             flurry_base Eigen3::Eigen
                      PRIVATE flurry_io PkgConfig::OSMESA PkgConfig::EGL flurry_warnings)

# The camera and image settings alone (plain data): what the scene loader fills from [render].
add_library(flurry_view INTERFACE)
flurry_include_root(flurry_view render HEADERS view.h text_template.h overlay_placeholders.h)
target_link_libraries(flurry_view INTERFACE Eigen3::Eigen flurry_base)
