#ifndef HUG_BENCH_VERSION_H
#define HUG_BENCH_VERSION_H
/* The hugbench that is running.
 *
 * bench_version_number(): the project's version (CMakeLists.txt's
 * project(VERSION)), e.g. "0.1.0".
 * bench_version_revision(): the git revision of the tree it was built from,
 * as `git describe --always --dirty` said at build time (every build looks
 * again, not only a configure), e.g. "51b65aa" or "51b65aa-dirty";
 * "unknown" when the tree was not a git checkout.
 * Both return static strings, never NULL. */
const char *bench_version_number(void);
const char *bench_version_revision(void);
#endif
