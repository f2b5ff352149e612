/* The C side of the layout comparison in abi_check.cpp. */
#include "abi_layout.h"

const size_t live_c_layout[] = {LIVE_LAYOUT_FACTS};
const size_t live_c_layout_count = sizeof live_c_layout / sizeof live_c_layout[0];
