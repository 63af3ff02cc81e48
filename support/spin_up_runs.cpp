// The spin-up beam's runs (flexcond/scenes/spin_up_beam.hpp), compiled once for the example
// (examples/spin_up_beam.cpp) and the test (tests/effects/test_spin_up.cpp).
#include "flexcond/scenes/spin_up_beam.hpp"

namespace flexcond::scenes {
template SpinUpRun run_spin_up<4>(const SpinUpOptions&);
template SpinUpRun run_spin_up<8>(const SpinUpOptions&);
template SpinUpRun run_spin_up<16>(const SpinUpOptions&);
template SpinUpRun run_spin_up<32>(const SpinUpOptions&);
}  // namespace flexcond::scenes
