# A small JSON reader, the string escaping and exact-double writer the writers need, and the
# typed field reads (fields.h) with errors that name the file and key: the goldens' sidecars,
# the bake's manifest, chunk records, farm plans, the automatic method's cache. Plain C++.
add_library(flurry_json STATIC json.cpp fields.cpp)
flurry_include_root(flurry_json json)
target_link_libraries(flurry_json PUBLIC flurry_base PRIVATE flurry_warnings)
