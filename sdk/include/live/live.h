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
 *   entry.h    the one exported symbol, live_plugin_entry
 *
 * and the host extensions a plugin may ask for with live_host::get_extension:
 *
 *   control.h  a generator ends its own task (live.host.task-control/1)
 *   recording.h records bones into a clip of the library (live.host.recording/1)
 *   scene.h    characters, their placement and clip summaries, for decision scripts
 *   status.h   a task's one-line status and its named figures (task-status/1, task-metric/1)
 *   underlying.h this frame's blend of the other tasks under a task (underlying-pose/2)
 *
 * Nothing here allocates, throws or depends on C++: a plugin may be written in C.
 */
#ifndef LIVE_LIVE_H
#define LIVE_LIVE_H

#include "character.h"
#include "common.h"
#include "control.h"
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
