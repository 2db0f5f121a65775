/* Escaping for XML, HTML and SVG output. */
#include <string.h>

#include "xml.h"

/* Length of the valid UTF-8 sequence at s (n bytes left), 0 if invalid;
 * *cp receives the code point. */
static size_t utf8_len(const unsigned char *s, size_t n, unsigned long *cp) {
  unsigned char c = s[0];
  size_t len;
  unsigned long v, min;
  if (c < 0x80) {
    *cp = c;
    return 1;
  } else if ((c & 0xE0) == 0xC0) {
    len = 2, v = c & 0x1Fu, min = 0x80;
  } else if ((c & 0xF0) == 0xE0) {
    len = 3, v = c & 0x0Fu, min = 0x800;
  } else if ((c & 0xF8) == 0xF0) {
    len = 4, v = c & 0x07u, min = 0x10000;
  } else {
    return 0;
  }
  if (len > n) return 0;
  for (size_t i = 1; i < len; i++) {
    if ((s[i] & 0xC0) != 0x80) return 0;
    v = (v << 6) | (s[i] & 0x3Fu);
  }
  if (v < min || v > 0x10FFFF || (v >= 0xD800 && v <= 0xDFFF)) return 0;
  *cp = v;
  return len;
}

static const char REPLACEMENT[] = "\xEF\xBF\xBD"; /* U+FFFD */

void rpt_xml_put(FILE *f, const char *str, size_t max, int in_attr) {
  if (!str) return;
  const unsigned char *s = (const unsigned char *)str;
  size_t n = strlen(str), i = 0;
  size_t limit = n > max ? max : n;
  while (i < limit) {
    unsigned long cp;
    size_t len = utf8_len(s + i, n - i, &cp);
    if (len == 0) {
      fputs(REPLACEMENT, f);
      i++;
      continue;
    }
    if (i + len > limit) break; /* do not cut a character */
    switch (cp) {
    case '&':
      fputs("&amp;", f);
      break;
    case '<':
      fputs("&lt;", f);
      break;
    case '>':
      fputs("&gt;", f);
      break;
    case '"':
      fputs("&quot;", f);
      break;
    case '\'':
      fputs("&#39;", f);
      break;
    case '\t':
    case '\n':
    case '\r':
      if (in_attr || cp == '\r')
        fprintf(f, "&#%lu;", cp);
      else
        fputc((int)cp, f);
      break;
    default:
      if (cp < 0x20 || cp == 0x7F || cp == 0xFFFE || cp == 0xFFFF)
        fputs(REPLACEMENT, f);
      else
        fwrite(s + i, 1, len, f);
    }
    i += len;
  }
  if (n > limit) fprintf(f, "... [truncated, %zu bytes]", n);
}
