/* LIVE SDK: parameters that a plugin declares and the host fills in.
 *
 * A plugin declares each of its parameters (id, name, type, bounds, default, unit) so that any
 * front end (a task file, the GUI's task editor, a script) can build, check and edit values for a
 * plugin it has never seen. Values reach the plugin as a live_param_set when a task is checked or
 * started.
 */
#ifndef LIVE_PARAMS_H
#define LIVE_PARAMS_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum live_param_type {
  LIVE_PARAM_BOOL = 0,        /* `number` is 0 or 1 */
  LIVE_PARAM_INT = 1,         /* `number` holds a whole number within [min_value, max_value] */
  LIVE_PARAM_FLOAT = 2,       /* `number` within [min_value, max_value] */
  LIVE_PARAM_CHOICE = 3,      /* `text` is one of `choices` */
  LIVE_PARAM_STRING = 4,      /* `text` is free text (a clip name, an object name, ...) */
  LIVE_PARAM_FLOAT_ARRAY = 5, /* `numbers`: elements of `tuple_size` numbers, each number within
                                 [min_value, max_value], between min_count and max_count elements */
  LIVE_PARAM_STRING_LIST = 6  /* `texts`: between min_count and max_count entries */
} live_param_type;

/* What a text or number refers to, so that a front end can offer a fitting editor (a list of the
 * character's clips, of the scene's objects, ...). A hint never changes how a value is checked. */
typedef enum live_param_hint {
  LIVE_PARAM_HINT_NONE = 0,
  LIVE_PARAM_HINT_CLIP = 1,   /* a clip of the character's library */
  LIVE_PARAM_HINT_OBJECT = 2, /* a scene object */
  LIVE_PARAM_HINT_BONE = 3,   /* a bone or group of the character */
  LIVE_PARAM_HINT_FILE = 4,   /* a file path, read by the host on the plugin's behalf */
  /* The name of a clip the task adds to the character's library by the time it ends (a
   * recording). A later task of the same run may name that clip in a LIVE_PARAM_HINT_CLIP
   * parameter although the library does not hold it yet: when validate() refuses only that
   * parameter (so check clip names last), the host accepts a task that starts after the
   * recording task's end, and the generator finds the clip at start(). */
  LIVE_PARAM_HINT_NEW_CLIP = 5
} live_param_hint;

enum {
  /* The value must be given: the declared default is never used. */
  LIVE_PARAM_FLAG_REQUIRED = 1u << 0
};

/* One declared parameter. Owned by the plugin, constant, and valid from the plugin's init() to
 * its deinit(); the host may read it from any thread. Fields that do not apply to the type are
 * zero / NULL. */
typedef struct live_param_info {
  const char* id;          /* stable, lower case [a-z0-9_], the key in task files */
  const char* name;        /* human-readable, for the GUI */
  const char* description; /* one sentence, for tooltips and `live plugins` */
  uint32_t type;           /* a live_param_type */
  uint32_t flags;          /* LIVE_PARAM_FLAG_* */
  uint32_t hint;           /* a live_param_hint */
  const char* unit;        /* "deg", "s", "m", "" for none */

  double min_value; /* INT, FLOAT, FLOAT_ARRAY: the bounds, inclusive */
  double max_value;

  double default_value;     /* BOOL, INT, FLOAT */
  const char* default_text; /* CHOICE (one of the choices), STRING */

  const char* const* choices; /* CHOICE: the allowed texts */
  uint32_t choice_count;

  const double* default_numbers; /* FLOAT_ARRAY: flattened, default_number_count numbers */
  uint32_t default_number_count;
  uint32_t tuple_size; /* FLOAT_ARRAY: numbers per element (3 for a vector, 1 for a list) */
  uint32_t min_count;  /* FLOAT_ARRAY: elements; STRING_LIST: entries */
  uint32_t max_count;
} live_param_info;

/* One value. Only the fields of its type are meaningful. */
typedef struct live_param_value {
  const char* id;        /* the declared id */
  uint32_t type;         /* the declared live_param_type */
  double number;         /* BOOL, INT, FLOAT */
  const char* text;      /* CHOICE, STRING; never NULL for those types */
  const double* numbers; /* FLOAT_ARRAY, flattened: number_count = elements * tuple_size */
  uint32_t number_count;
  const char* const* texts; /* STRING_LIST */
  uint32_t text_count;
} live_param_value;

/* A set of values. The host always passes one value per declared parameter, in declaration
 * order, with defaults filled in for what the user left out; a plugin must still check what it
 * receives (a validator sends wrong sets on purpose) and refuse with LIVE_ERROR_INVALID_PARAMETER
 * and the parameter's id in live_error.param. Owned by the caller, valid only during the call
 * that receives it: copy what you keep. */
typedef struct live_param_set {
  uint32_t count;
  const live_param_value* values;
} live_param_set;

#ifdef __cplusplus
}
#endif

#endif /* LIVE_PARAMS_H */
