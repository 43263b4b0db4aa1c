/* The loops of `loops_body.h` as `loops_inline.c` builds them, but with the emitted (53) of
 * fixed tuning, `inline/stribeck_53_fixed.h` (its gains, eps and limit macros, as CasADi's C has
 * them as literals); the rest as there. */
#include "inline/arm2_95.h"
#include "inline/stribeck_53_fixed.h"

#define CASADI_SYMBOL_EXPORT static
#define CASADI_CODEGEN_PREFIX
#define CODEGEN_PREFIX fixed53_
#include "casadi_53.c"
#undef CODEGEN_PREFIX
#define CODEGEN_PREFIX fixed95_
#include "casadi_95.c"

#define PEERS(name) peers_fixed_##name
#include "loops_body.h"
