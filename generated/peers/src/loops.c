/* The loops of `loops_body.h` with each controller in its own translation unit: the emitted
 * `stribeck_53.c` and `arm2_95.c`, CasADi's `casadi_53.c` and `casadi_95.c` (compiled apart by
 * the build script), called as firmware built from separate files calls a controller. */
#include "arm2_95.h"
#include "casadi_53.h"
#include "casadi_95.h"
#include "stribeck_53.h"

#define PEERS(name) peers_##name
#include "loops_body.h"
