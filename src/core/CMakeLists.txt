st_add_library(core SOURCES pixel_format.cpp image.cpp)
