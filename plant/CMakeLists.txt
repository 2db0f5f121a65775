# libhug_plant: the vehicle model.  Pure C11 + libm: no I/O, no clock, no
# allocation.
add_library(hug_plant STATIC
  src/model.c src/hull.c src/mass.c src/forces.c src/dynamics.c src/glide.c src/linalg.c)
target_include_directories(hug_plant PUBLIC include PRIVATE src)
target_link_libraries(hug_plant PUBLIC m PRIVATE hug_warnings)
