// Fig. 2 (bench_solve.hpp) at 0 ... 4 modes.
#include "bench_solve.hpp"

FC_NM(0)
FC_NM(2)
FC_NM(4)
FC_FORM(4)
