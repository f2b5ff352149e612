/* The SDK seen from C11: the ABI facts a plugin written in C relies on, and a plugin entry defined
 * the way live.h promises works in C. Built with -std=c11 -pedantic -Werror, so a C++ construct
 * slipping into a header fails the build; the run checks what a static assertion cannot. */
#include <live/live.h>
#include <stdio.h>
#include <string.h>

_Static_assert(LIVE_ABI_VERSION_MAJOR == 1, "this test describes ABI 1");
_Static_assert(LIVE_OK == 0, "`if (status)` must read as `if it failed`");
_Static_assert(sizeof(live_status) == 4, "live_status is an int32_t");
_Static_assert((live_status)-1 < 0, "live_status is signed");

/* glTF stores rotations as four floats x, y, z, w, and translations as three floats: a pose
 * buffer is copied into a glTF accessor as it is. */
_Static_assert(sizeof(live_quat) == 16, "live_quat is four floats");
_Static_assert(offsetof(live_quat, x) == 0 && offsetof(live_quat, y) == 4 &&
                   offsetof(live_quat, z) == 8 && offsetof(live_quat, w) == 12,
               "live_quat is laid out as glTF's x, y, z, w");
_Static_assert(sizeof(live_vec3) == 12 && offsetof(live_vec3, z) == 8, "live_vec3 is x, y, z");
_Static_assert(sizeof(live_mat4) == 64, "live_mat4 is sixteen floats");
_Static_assert(sizeof(live_version) == 12, "live_version is three uint32_t");
_Static_assert(sizeof(live_error) == LIVE_ERROR_MESSAGE_CAPACITY + LIVE_ERROR_PARAM_CAPACITY,
               "live_error holds its two text fields and nothing else");

static int failures = 0;

static void check(int passed, const char* what, int line) {
  if (!passed) {
    fprintf(stderr, "abi_check.c:%d: failed: %s\n", line, what);
    ++failures;
  }
}
#define CHECK(condition) check((condition) ? 1 : 0, #condition, __LINE__)

/* A plugin in C: one MCM factory that offers nothing, behind the entry macro of entry.h. */
static uint32_t no_mcm_count(const live_mcm_factory* factory) {
  (void)factory;
  return 0;
}

static const live_mcm_descriptor* no_mcm_descriptor(const live_mcm_factory* factory,
                                                    uint32_t index) {
  (void)factory;
  (void)index;
  return NULL;
}

static const live_mcm* no_mcm_create(const live_mcm_factory* factory, const live_host* host,
                                     const char* mcm_id, const live_character* character,
                                     live_error* error) {
  (void)factory;
  (void)host;
  (void)mcm_id;
  (void)character;
  (void)error;
  return NULL;
}

static const live_mcm_factory factory = {no_mcm_count, no_mcm_descriptor, no_mcm_create};
static bool initialised = false;

static bool plugin_init(const char* plugin_path) {
  (void)plugin_path;
  initialised = true;
  return true;
}

static void plugin_deinit(void) {
  initialised = false;
}

static const void* plugin_get_factory(const char* factory_id) {
  if (!initialised || factory_id == NULL) return NULL;
  return strcmp(factory_id, LIVE_MCM_FACTORY_ID) == 0 ? &factory : NULL;
}

static const live_plugin_descriptor descriptor = {"org.live.test.c-plugin", "C plugin", "LIVE",
                                                  "1.0.0", "A plugin entry written in C."};

LIVE_DEFINE_ENTRY = {LIVE_ABI_VERSION_INIT, &descriptor, plugin_init, plugin_deinit,
                     plugin_get_factory};

int main(void) {
  const live_version same = LIVE_ABI_VERSION_INIT;
  const live_version later_minor = {LIVE_ABI_VERSION_MAJOR, LIVE_ABI_VERSION_MINOR + 3, 7};
  const live_version older_major = {LIVE_ABI_VERSION_MAJOR - 1, 9, 0};
  const live_version newer_major = {LIVE_ABI_VERSION_MAJOR + 1, 0, 0};
  CHECK(same.major == 1 && same.minor == LIVE_ABI_VERSION_MINOR &&
        same.revision == LIVE_ABI_VERSION_REVISION);
  CHECK(live_version_is_compatible(same));
  CHECK(live_version_is_compatible(later_minor));
  CHECK(!live_version_is_compatible(older_major));
  CHECK(!live_version_is_compatible(newer_major));

  /* The ids are part of the ABI: a host and a plugin match them as text. */
  CHECK(strcmp(LIVE_PLUGIN_ENTRY_SYMBOL, "live_plugin_entry") == 0);
  CHECK(strcmp(LIVE_MCM_FACTORY_ID, "live.mcm-factory/1") == 0);
  CHECK(strcmp(LIVE_DECISION_FACTORY_ID, "live.decision-factory/2") == 0);

  CHECK(live_plugin_entry.abi_version.major == LIVE_ABI_VERSION_MAJOR);
  CHECK(live_plugin_entry.descriptor == &descriptor);
  CHECK(live_plugin_entry.get_factory(LIVE_MCM_FACTORY_ID) == NULL); /* before init() */
  CHECK(live_plugin_entry.init("abi_check"));
  CHECK(live_plugin_entry.get_factory(LIVE_MCM_FACTORY_ID) == &factory);
  CHECK(live_plugin_entry.get_factory("live.mcm-factory/2") == NULL);
  CHECK(live_plugin_entry.get_factory(LIVE_DECISION_FACTORY_ID) == NULL);
  live_plugin_entry.deinit();
  CHECK(live_plugin_entry.get_factory(LIVE_MCM_FACTORY_ID) == NULL);

  /* A caller zeroes the error record; an empty one must read as two empty strings. */
  live_error error;
  memset(&error, 0, sizeof error);
  CHECK(error.message[0] == '\0' && error.param[0] == '\0');

  if (failures == 0) printf("C11: the SDK headers compile and hold their ABI facts\n");
  return failures == 0 ? 0 : 1;
}
