/* The loops of `loops_body.h` with every controller in this translation unit, so that the
 * compiler may inline each step into its loop, ours and CasADi's alike: the emitted header-only
 * `inline/stribeck_53.h` and `inline/arm2_95.h`, and CasADi's `casadi_53.c` and `casadi_95.c`
 * included as source, their exported functions made `static` and their internal names given
 * prefixes of their own (CasADi's own switches), so that they clash neither with each other nor
 * with the copies `loops.c` calls. */
#include "inline/arm2_95.h"
#include "inline/stribeck_53.h"

#define CASADI_SYMBOL_EXPORT static
#define CASADI_CODEGEN_PREFIX
#define CODEGEN_PREFIX inline53_
#include "casadi_53.c"
#undef CODEGEN_PREFIX
#define CODEGEN_PREFIX inline95_
#include "casadi_95.c"

#define PEERS(name) peers_inline_##name
#include "loops_body.h"
