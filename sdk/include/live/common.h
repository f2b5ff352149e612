/* LIVE SDK: what every other header uses: status codes, the error record, small math types.
 *
 * Units everywhere: metres, seconds, radians (unless a parameter's declared unit says otherwise).
 * Frames are right-handed with Y up, as in glTF.
 */
#ifndef LIVE_COMMON_H
#define LIVE_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include "version.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Marks the one symbol a plugin library exports (see entry.h). Plugins are built with hidden
 * visibility, so nothing else leaks out of them. */
#if defined(_WIN32)
#define LIVE_EXPORT __declspec(dllexport)
#elif defined(__GNUC__)
#define LIVE_EXPORT __attribute__((visibility("default")))
#else
#define LIVE_EXPORT
#endif

/* Every call that can fail returns one of these. LIVE_OK is zero so that `if (status)` reads as
 * "if it failed". Codes may be added in later minor versions: treat an unknown one as an error. */
typedef int32_t live_status;
enum {
  LIVE_OK = 0,
  LIVE_ERROR_INVALID_ARGUMENT = 1,  /* a NULL pointer, an index out of range, a bad state */
  LIVE_ERROR_INVALID_PARAMETER = 2, /* a task parameter was refused; the error names it */
  LIVE_ERROR_NOT_FOUND = 3,         /* an unknown id, bone, object or clip */
  LIVE_ERROR_UNSUPPORTED = 4,       /* the request is valid but this implementation cannot do it */
  LIVE_ERROR_FAILED = 5,            /* the operation ran and failed; the message says why */
  LIVE_ERROR_INTERNAL = 6 /* a bug: an exception caught at the boundary, a broken invariant */
};

/* Capacities of the fixed text fields below, terminating NUL included. */
#define LIVE_ERROR_MESSAGE_CAPACITY 512
#define LIVE_ERROR_PARAM_CAPACITY 64

/* Where a callee explains a failure. The caller owns it (usually on its stack), zeroes it before
 * the call, and reads it only when the call did not return LIVE_OK. The callee writes
 * NUL-terminated UTF-8 text, truncated to fit; it never keeps the pointer after returning.
 * `param` names the parameter at fault when the failure is about one, else stays empty. */
typedef struct live_error {
  char message[LIVE_ERROR_MESSAGE_CAPACITY];
  char param[LIVE_ERROR_PARAM_CAPACITY];
} live_error;

typedef enum live_log_level {
  LIVE_LOG_DEBUG = 0,
  LIVE_LOG_INFO = 1,
  LIVE_LOG_WARNING = 2,
  LIVE_LOG_ERROR = 3
} live_log_level;

/* A unit quaternion (x, y, z: the vector part; w: the scalar part), the same layout as glTF. */
typedef struct live_quat {
  float x, y, z, w;
} live_quat;

typedef struct live_vec3 {
  float x, y, z;
} live_vec3;

/* A 4x4 matrix in column-major order (m[12], m[13], m[14] hold the translation), as in glTF. */
typedef struct live_mat4 {
  float m[16];
} live_mat4;

#ifdef __cplusplus
}
#endif

#endif /* LIVE_COMMON_H */
