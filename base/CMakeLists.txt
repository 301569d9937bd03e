# Header-only: the Error and Result types every library returns.
add_library(flurry_base INTERFACE)
flurry_include_root(flurry_base base)
