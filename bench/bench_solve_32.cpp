// Fig. 2 (bench_solve.hpp) at 32 modes.
#include "bench_solve.hpp"

FC_NM(32)
FC_FORM(32)
