# A small JSON reader and the string escaping the writers need (the goldens' sidecars, the
# bake's manifest, chunk records, farm plans, the automatic method's cache). Plain C++.
add_library(flurry_json STATIC json.cpp)
flurry_include_root(flurry_json json)
target_link_libraries(flurry_json PUBLIC flurry_base PRIVATE flurry_warnings)
