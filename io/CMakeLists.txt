# Atomic output files (temporary name, renamed when complete) for every writer, and whole-file
# reads. Plain C++: no GL, no FFmpeg.
add_library(flurry_io STATIC output_file.cpp)
flurry_include_root(flurry_io io)
target_link_libraries(flurry_io PUBLIC flurry_base PRIVATE flurry_warnings)
