// Fig. 2 (bench_solve.hpp) at 8 modes.
#include "bench_solve.hpp"

FC_NM(8)
FC_FORM(8)
