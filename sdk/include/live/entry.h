/* LIVE SDK: the one symbol a plugin library exports.
 *
 * A plugin is a shared library that exports a single data symbol, `live_plugin_entry`, of type
 * live_entry, and nothing else (build it with hidden visibility). The host finds it, checks
 * its ABI version, calls init(), then asks get_factory() for the factories it knows:
 *
 *   LIVE_MCM_FACTORY_ID      "live.mcm-factory/1"       (mcm.h)
 *   LIVE_DECISION_FACTORY_ID "live.decision-factory/2"  (decision.h)
 *   LIVE_DEVICE_FACTORY_ID   "live.device-factory/1"    (device.h)
 *
 * A factory id carries a revision: a later, incompatible factory gets a new id ("/2") and the
 * old one may still be offered beside it.
 *
 * Threads: init(), deinit() and get_factory() are called from the host's main thread.
 */
#ifndef LIVE_ENTRY_H
#define LIVE_ENTRY_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LIVE_PLUGIN_ENTRY_SYMBOL "live_plugin_entry"

/* Describes the library as a whole. Owned by the plugin; constant for the library's life. */
typedef struct live_plugin_descriptor {
  const char* id;   /* reverse-domain, unique among loaded plugins: "org.live.pose" */
  const char* name; /* for people: "Pose" */
  const char* vendor;
  const char* version; /* the plugin's own version, "1.0.0" */
  const char* description;
} live_plugin_descriptor;

typedef struct live_entry {
  live_version abi_version; /* LIVE_ABI_VERSION_INIT: the SDK the plugin was built with */
  const live_plugin_descriptor* descriptor;

  /* Called once after the library is loaded, before any other call. `plugin_path` is the
   * library's file, owned by the host and valid during the call. Returns false to refuse to run
   * (the host then unloads the library without calling deinit()). The host may call init() again
   * after deinit(). */
  bool (*init)(const char* plugin_path);

  /* Called once when the host no longer needs the library, after every instance is destroyed. */
  void (*deinit)(void);

  /* Returns the factory with this id (a struct from mcm.h or decision.h), or NULL for an id the
   * plugin does not offer. Valid until deinit(). Only between init() and deinit(). */
  const void* (*get_factory)(const char* factory_id);
} live_entry;

/* Defines the entry symbol with C linkage and default visibility, in C and in C++:
 *   LIVE_DEFINE_ENTRY = { LIVE_ABI_VERSION_INIT, &descriptor, init, deinit, get_factory };
 */
#ifdef __cplusplus
#define LIVE_DEFINE_ENTRY extern "C" LIVE_EXPORT const live_entry live_plugin_entry
#else
#define LIVE_DEFINE_ENTRY LIVE_EXPORT const live_entry live_plugin_entry
#endif

#ifdef __cplusplus
}
#endif

#endif /* LIVE_ENTRY_H */
