// Fig. 2 (bench_solve.hpp) at 16 modes.
#include "bench_solve.hpp"

FC_NM(16)
FC_FORM(16)
