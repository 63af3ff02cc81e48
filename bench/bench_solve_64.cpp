// Fig. 2 (bench_solve.hpp) at 64 modes.
#include "bench_solve.hpp"

FC_NM(64)
