# libhug_plant: the vehicle model.  Pure C11 + libm: no I/O, no clock, no
# allocation.
add_library(hug_plant STATIC
  src/model.c src/hull.c src/mass.c src/forces.c src/dynamics.c src/glide.c src/modes.c src/linalg.c src/sensors.c src/seawater.c)
target_include_directories(hug_plant PUBLIC include PRIVATE src)
target_link_libraries(hug_plant PUBLIC m PRIVATE hug_warnings)
# The real-time step is the hot path of every run: optimise it fully.
target_compile_options(hug_plant PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)
# Nothing reads errno after the plant's calls to libm (it has no error path
# through errno): sqrt then compiles to the instruction alone, with no call
# for a negative argument.  The results are the same.
target_compile_options(hug_plant PRIVATE -fno-math-errno)
# The step is a chain of small functions across files; let the compiler
# inline across them when it can.
include(CheckIPOSupported)
check_ipo_supported(RESULT hug_ipo OUTPUT hug_ipo_msg LANGUAGES C)
if(hug_ipo AND NOT HUG_SANITIZE AND NOT HUG_FUZZ AND NOT HUG_TSAN)
  set_property(TARGET hug_plant PROPERTY INTERPROCEDURAL_OPTIMIZATION TRUE)
endif()
