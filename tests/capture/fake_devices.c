/* A test plugin that offers only live.device-factory/1 (no MCM, no decision unit), with two
 * devices that exist only here: a 3D mouse it "drives" and a keyboard it does not. Its record()
 * writes a replay of three reports without waiting, so that `live devices record` can be tested
 * without hardware. Plain C against the C headers alone. */
#include <live/live.h>

#include <stdio.h>
#include <string.h>

static int initialised = 0;

static live_status fail(live_error* error, live_status status, const char* message) {
  if (error != NULL) {
    snprintf(error->message, sizeof error->message, "%s", message);
    error->param[0] = '\0';
  }
  return status;
}

static live_status enumerate(const live_device_factory* factory, live_device_visitor visit,
                             void* user_data, live_error* error) {
  live_device_info mouse;
  live_device_info keyboard;
  (void)factory;
  if (visit == NULL) return fail(error, LIVE_ERROR_INVALID_ARGUMENT, "no visitor");
  memset(&mouse, 0, sizeof mouse);
  mouse.vendor_id = 0x256f;
  mouse.product_id = 0xc635;
  mouse.usage_page = 0x0001;
  mouse.usage = 0x0008;
  mouse.path = "fake:mouse-0";
  mouse.manufacturer = "3Dconnexion";
  mouse.product = "SpaceMouse Compact";
  mouse.serial = "";
  mouse.supported = true;
  mouse.kind = "3D mouse";
  visit(user_data, &mouse);
  memset(&keyboard, 0, sizeof keyboard);
  keyboard.vendor_id = 0x046d;
  keyboard.product_id = 0xc31c;
  keyboard.usage_page = 0x0001;
  keyboard.usage = 0x0006;
  keyboard.path = "fake:keyboard-0";
  keyboard.manufacturer = "Logitech";
  keyboard.product = "USB Keyboard";
  keyboard.serial = "";
  keyboard.supported = false;
  keyboard.kind = "";
  visit(user_data, &keyboard);
  return LIVE_OK;
}

static live_status record(const live_device_factory* factory, const char* device, const char* file,
                          double seconds, uint64_t* report_count, live_error* error) {
  FILE* out;
  (void)factory;
  if (device == NULL || file == NULL || !(seconds > 0.0)) {
    return fail(error, LIVE_ERROR_INVALID_ARGUMENT, "no device, file or duration");
  }
  if (strcmp(device, "fake:mouse-0") != 0) {
    return fail(error, LIVE_ERROR_NOT_FOUND, "no fake device has that path");
  }
  out = fopen(file, "wb");
  if (out == NULL) return fail(error, LIVE_ERROR_FAILED, "the file cannot be written");
  fputs("live-replay 1\ndevice spacemouse 256f c635 3Dconnexion SpaceMouse Compact\n", out);
  fputs("0.000000 report 01 00 00 00 00 00 00 00 00 00 00 5e 01\n", out);
  fprintf(out, "%.6f report 03 01\n", seconds / 2);
  fprintf(out, "%.6f report 01 00 00 00 00 00 00 00 00 00 00 00 00\n", seconds);
  if (fclose(out) != 0) return fail(error, LIVE_ERROR_FAILED, "writing failed");
  if (report_count != NULL) *report_count = 3;
  return LIVE_OK;
}

static const live_device_factory factory = {"fake devices 1.0", &enumerate, &record};

static bool init(const char* path) {
  (void)path;
  initialised = 1;
  return true;
}

static void deinit(void) {
  initialised = 0;
}

static const void* get_factory(const char* id) {
  if (!initialised || id == NULL) return NULL;
  if (strcmp(id, LIVE_DEVICE_FACTORY_ID) == 0) return &factory;
  return NULL;
}

static const live_plugin_descriptor descriptor = {"org.live.test.fake-devices", "Fake devices",
                                                  "LIVE tests", "1.0.0",
                                                  "Two devices that exist only in this library."};

LIVE_DEFINE_ENTRY = {LIVE_ABI_VERSION_INIT, &descriptor, &init, &deinit, &get_factory};
