/* LIVE SDK: ABI version.
 *
 * The ABI between the LIVE host and its plugins is plain C. Its major number changes only when a
 * released structure or function changes shape; the host refuses a plugin of another major. The
 * minor number grows when something is appended (a field at the end of a struct whose size is
 * given, a new extension id, a new enum value); a plugin built against an older minor still loads.
 */
#ifndef LIVE_VERSION_H
#define LIVE_VERSION_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define LIVE_ABI_VERSION_MAJOR 1
#define LIVE_ABI_VERSION_MINOR 1
#define LIVE_ABI_VERSION_REVISION 0

typedef struct live_version {
  uint32_t major;
  uint32_t minor;
  uint32_t revision;
} live_version;

#define LIVE_ABI_VERSION_INIT \
  { LIVE_ABI_VERSION_MAJOR, LIVE_ABI_VERSION_MINOR, LIVE_ABI_VERSION_REVISION }

/* True when something built against `version` can talk to this header's ABI. */
static inline bool live_version_is_compatible(live_version version) {
  return version.major == LIVE_ABI_VERSION_MAJOR;
}

#ifdef __cplusplus
}
#endif

#endif /* LIVE_VERSION_H */
