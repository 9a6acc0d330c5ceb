# Examples (see Examples/README.md). The Python ones run from the source tree.
add_subdirectory(Cxx)
