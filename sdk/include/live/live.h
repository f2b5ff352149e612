/* LIVE SDK, the C ABI between the LIVE host and its plugins. Include this one header.
 *
 *   version.h  the ABI version and its compatibility rule
 *   common.h   status codes, the error record, quaternions, vectors, matrices
 *   params.h   parameters a plugin declares and the host fills in
 *   skeleton.h the character's bones, groups and poses as plugins see them
 *   task.h     tasks, their states, weight functions, the pose view a generator writes into
 *   host.h     the services the host offers (log, skeleton, previous pose, scene, clock)
 *   character.h the host extension for bone properties (mass, limits) and clips
 *   mcm.h      motion generators: factory and instance
 *   decision.h decision units (script languages): factory and instance
 *   device.h   input devices a plugin reads (listing, raw recording): the device factory
 *   recording.h the host extension that records bones into a clip of the library
 *   entry.h    the one exported symbol, live_plugin_entry
 *
 * Nothing here allocates, throws or depends on C++: a plugin may be written in C.
 */
#ifndef LIVE_LIVE_H
#define LIVE_LIVE_H

#include "character.h"
#include "common.h"
#include "decision.h"
#include "device.h"
#include "entry.h"
#include "host.h"
#include "mcm.h"
#include "params.h"
#include "recording.h"
#include "scene.h"
#include "skeleton.h"
#include "status.h"
#include "task.h"
#include "underlying.h"
#include "version.h"

#endif /* LIVE_LIVE_H */
