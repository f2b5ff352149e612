/* LIVE SDK: input devices, as the plugins that read them know them.
 *
 * A plugin that reads input devices (3D mice, trackers) offers the factory
 * LIVE_DEVICE_FACTORY_ID (see entry.h) beside its MCMs, so that the host can list what is plugged
 * in and record a device's raw reports without knowing any device itself: which vendor and
 * product ids a plugin drives, and how their reports read, stay in the plugin. `live devices`
 * asks every loaded plugin that offers this factory.
 *
 * A plugin may offer this factory alone, without MCMs.
 *
 * Threads: the host calls a device factory from its main thread, never from inside a frame
 * (enumeration and recording do I/O and may block). The factory must not keep any pointer the
 * host gives it beyond the call.
 */
#ifndef LIVE_DEVICE_H
#define LIVE_DEVICE_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LIVE_DEVICE_FACTORY_ID "live.device-factory/1"

/* One device as the plugin's device layer (hidapi, ...) sees it. Owned by the plugin; valid only
 * during the visit() call that receives it: copy what you keep. Strings are NUL-terminated UTF-8,
 * never NULL (empty when the device does not say). */
typedef struct live_device_info {
  uint16_t vendor_id;
  uint16_t product_id;
  uint16_t usage_page; /* HID usage page of the interface, 0 when unknown */
  uint16_t usage;      /* HID usage within the page, 0 when unknown */
  const char* path;    /* what record() and the plugin's tasks take to name it: "/dev/hidraw3" */
  const char* manufacturer; /* "3Dconnexion" */
  const char* product;      /* "SpaceMouse Compact" */
  const char* serial;
  bool supported;   /* whether this plugin can drive it in a task */
  const char* kind; /* what the plugin drives it as ("3D mouse"), "" when unsupported */
} live_device_info;

/* Called once per device by enumerate(), on the thread that called enumerate(). */
typedef void (*live_device_visitor)(void* user_data, const live_device_info* device);

typedef struct live_device_factory live_device_factory;

/* Owned by the plugin, valid until its deinit(). */
struct live_device_factory {
  /* A short name of the device layer for people: "hidapi 0.13.1 (hidraw)". */
  const char* backend;

  /* Lists the devices present now, calling visit(user_data, device) once for each, every device
   * the layer sees (supported or not). `user_data` is the host's, passed through untouched.
   * Returns LIVE_OK (also when there is no device), or an error when the layer itself failed. */
  live_status (*enumerate)(const live_device_factory* factory, live_device_visitor visit,
                           void* user_data, live_error* error);

  /* Records the raw reports of the device `device` (a path given by enumerate()) into the file
   * `file` (created or replaced) for `seconds` seconds, with their times, in the plugin's replay
   * format: a task of the plugin plays such a file as if the device were there. Blocks the
   * calling thread for up to `seconds` (plus the time to open the device). On success writes the
   * number of reports kept into *report_count (which may be NULL). Fails with
   * LIVE_ERROR_NOT_FOUND when there is no such device, LIVE_ERROR_FAILED when it cannot be opened
   * or read, or the file cannot be written; the message says which. */
  live_status (*record)(const live_device_factory* factory, const char* device, const char* file,
                        double seconds, uint64_t* report_count, live_error* error);
};

#ifdef __cplusplus
}
#endif

#endif /* LIVE_DEVICE_H */
