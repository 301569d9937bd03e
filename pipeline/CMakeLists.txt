# The clip pipeline every command that draws goes through (render, regress, encode): the plan of a
# render from the scene and the options, the simulation feed (a frame ahead, on its own thread),
# the overlays and plots, the frame pipeline (PNGs and the encoder on a writer thread), progress
# lines, and a regression case's frames. Stop requests come in as a sim::StopToken: the signal
# handling itself is the command's (cli/interrupt.h).
add_library(flurry_pipeline STATIC render_plan.cpp clip_preparation.cpp simulation_feed.cpp overlays.cpp
                                   frame_loops.cpp tile_layout.cpp framing.cpp
                                   frame_pipeline.cpp encode_options.cpp progress.cpp
                                   memory_limit.cpp regress_frames.cpp)
flurry_include_root(flurry_pipeline pipeline)
target_link_libraries(flurry_pipeline PUBLIC flurry_render flurry_media flurry_bake flurry_scene
                                             flurry_study flurry_regress flurry_sim flurry_base
                      PRIVATE flurry_io flurry_warnings)
