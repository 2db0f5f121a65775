/* rpt_in_open, rpt_out_open/commit/abort, rpt_path_join (hug/rpt_files.h):
 * a record is written through a temporary file and a rename, never through
 * a link; an input is a regular file of bounded size. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hug/rpt.h"
#include "hug/rpt_files.h"

static char dir[] = "/tmp/hug-rptfiles-XXXXXX";

static void put(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

static char *get(const char *path, char *buf, size_t n) {
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  size_t k = fread(buf, 1, n - 1, f);
  buf[k] = '\0';
  fclose(f);
  return buf;
}

/* Nothing but the target and what was there is left in dir. */
static int entries(void) {
  char cmd[256], out[64];
  snprintf(cmd, sizeof cmd, "ls -A %s | wc -l", dir);
  FILE *p = popen(cmd, "r");
  assert_non_null(p);
  assert_non_null(fgets(out, sizeof out, p));
  pclose(p);
  return atoi(out);
}

static void test_out_replaces_link(void **state) {
  (void)state;
  char victim[128], link[128], buf[64], err[512];
  rpt_out_t o;
  snprintf(victim, sizeof victim, "%s/victim.txt", dir);
  snprintf(link, sizeof link, "%s/events.csv", dir);
  put(victim, "victim\n");
  assert_int_equal(symlink(victim, link), 0);
  assert_int_equal(rpt_out_open(&o, link, err, sizeof err), 0);
  fputs("record\n", o.f);
  assert_string_equal(get(victim, buf, sizeof buf), "victim\n"); /* nothing before the commit */
  assert_int_equal(rpt_out_commit(&o, err, sizeof err), 0);
  struct stat st;
  assert_int_equal(lstat(link, &st), 0);
  assert_true(S_ISREG(st.st_mode));
  assert_string_equal(get(link, buf, sizeof buf), "record\n");
  assert_string_equal(get(victim, buf, sizeof buf), "victim\n");
  assert_int_equal(entries(), 2);
  unlink(link);
  unlink(victim);
}

static void test_out_abort_keeps_old(void **state) {
  (void)state;
  char path[128], buf[64], err[512];
  rpt_out_t o;
  snprintf(path, sizeof path, "%s/run.json", dir);
  put(path, "old\n");
  assert_int_equal(rpt_out_open(&o, path, err, sizeof err), 0);
  fputs("half a rec", o.f);
  rpt_out_abort(&o);
  assert_string_equal(get(path, buf, sizeof buf), "old\n");
  assert_int_equal(entries(), 1);
  /* a commit whose rename cannot happen (the folder went away) says so */
  char sub[128], p2[160];
  snprintf(sub, sizeof sub, "%s/sub", dir);
  assert_int_equal(mkdir(sub, 0700), 0);
  snprintf(p2, sizeof p2, "%s/x.json", sub);
  assert_int_equal(rpt_out_open(&o, p2, err, sizeof err), 0);
  assert_int_equal(unlink(o.tmp), 0);
  assert_int_equal(rmdir(sub), 0);
  assert_int_equal(rpt_out_commit(&o, err, sizeof err), RPT_EIO);
  assert_non_null(strstr(err, "x.json: cannot write"));
  unlink(path);
}

static void test_out_refuses_non_files(void **state) {
  (void)state;
  char fifo[128], link[128], err[512];
  rpt_out_t o;
  snprintf(fifo, sizeof fifo, "%s/out.fifo", dir);
  snprintf(link, sizeof link, "%s/null.txt", dir);
  assert_int_equal(mkfifo(fifo, 0600), 0);
  assert_int_equal(rpt_out_open(&o, fifo, err, sizeof err), RPT_EINVAL);
  assert_non_null(strstr(err, "a FIFO, not a file"));
  assert_null(o.f);
  assert_int_equal(symlink("/dev/null", link), 0);
  assert_int_equal(rpt_out_open(&o, link, err, sizeof err), RPT_EINVAL);
  assert_non_null(strstr(err, "a link to a device"));
  assert_int_equal(rpt_out_open(&o, dir, err, sizeof err), RPT_EINVAL);
  char longp[RPT_FILE_PATH_MAX + 10];
  memset(longp, 'a', sizeof longp - 1);
  longp[sizeof longp - 1] = '\0';
  assert_int_equal(rpt_out_open(&o, longp, err, sizeof err), RPT_EINVAL);
  assert_non_null(strstr(err, "too long"));
  assert_int_equal(entries(), 2);
  unlink(fifo);
  unlink(link);
}

static void test_in_open(void **state) {
  (void)state;
  char path[128], fifo[128], err[512];
  snprintf(path, sizeof path, "%s/in.txt", dir);
  snprintf(fifo, sizeof fifo, "%s/in.fifo", dir);
  put(path, "0123456789");
  FILE *f = rpt_in_open(path, 10, err, sizeof err);
  assert_non_null(f);
  fclose(f);
  assert_null(rpt_in_open(path, 9, err, sizeof err));
  assert_int_equal(errno, EFBIG);
  assert_non_null(strstr(err, "larger than 9 bytes"));
  assert_int_equal(mkfifo(fifo, 0600), 0);
  assert_null(rpt_in_open(fifo, 0, err, sizeof err)); /* at once: no writer is waited for */
  assert_int_equal(errno, EINVAL);
  assert_non_null(strstr(err, "not a regular file (a FIFO)"));
  assert_null(rpt_in_open("/dev/zero", 0, err, sizeof err));
  assert_non_null(strstr(err, "(a device)"));
  assert_null(rpt_in_open(dir, 0, err, sizeof err));
  assert_non_null(strstr(err, "(a directory)"));
  unlink(path);
  unlink(fifo);
}

static void test_join(void **state) {
  (void)state;
  char out[8];
  assert_int_equal(rpt_path_join(out, sizeof out, "ab", "cd"), 0);
  assert_string_equal(out, "ab/cd");
  assert_int_equal(rpt_path_join(out, sizeof out, "abc", "defg"), -1);
  assert_string_equal(out, "");
}

int main(void) {
  if (!mkdtemp(dir)) return 1;
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_out_replaces_link),
                                     cmocka_unit_test(test_out_abort_keeps_old),
                                     cmocka_unit_test(test_out_refuses_non_files),
                                     cmocka_unit_test(test_in_open), cmocka_unit_test(test_join)};
  int rc = cmocka_run_group_tests(tests, NULL, NULL);
  rmdir(dir);
  return rc;
}
