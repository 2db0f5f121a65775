# Writes OUT, the C source of bench_version.h's functions: the project's
# VERSION and the git revision of SRC as `git describe --always --dirty`
# says it now ("unknown" outside a git checkout).  Run at every build (the
# target hug_revision), it rewrites OUT only when its text changes, so an
# unchanged revision rebuilds nothing.
#   cmake -DSRC=DIR -DOUT=FILE -DVERSION=X.Y.Z -P revision.cmake
execute_process(COMMAND git -C "${SRC}" describe --always --dirty
  OUTPUT_VARIABLE rev OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT rev MATCHES "^[0-9A-Za-z._-]+$")
  set(rev unknown)
endif()
set(text "/* Generated at build time by bench/core/version/revision.cmake. */
#include \"hug/bench_version.h\"
const char *bench_version_number(void) { return \"${VERSION}\"; }
const char *bench_version_revision(void) { return \"${rev}\"; }
")
file(WRITE "${OUT}.tmp" "${text}")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.tmp")
