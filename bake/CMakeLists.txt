# Bakes and chunks (docs/commands.md): the bake run and its manifest, checkpoint files, and the
# record a chunk of frames leaves. Plain CPU code on the scene and the simulation: no GL.
add_library(flurry_bake STATIC bake.cpp manifest.cpp chunk_record.cpp)
flurry_include_root(flurry_bake bake)
target_link_libraries(flurry_bake PUBLIC flurry_scene flurry_sim flurry_view flurry_io flurry_base
                      PRIVATE flurry_json flurry_study flurry_warnings)
