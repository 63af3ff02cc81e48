// scenes::default_link<NM>() as flexcond-reduce ships it: the bodies are reduced at build time
// (flexcond_add_body in CMakeLists.txt) and compiled in here as data, so flexcond::default_links
// holds no FE, eigen-solver or set-up code and a run-time-only program may link it.
#include "flexcond/scenes/default_link.hpp"

#include "default_link_0.hpp"
#include "default_link_1.hpp"
#include "default_link_16.hpp"
#include "default_link_2.hpp"
#include "default_link_32.hpp"
#include "default_link_4.hpp"
#include "default_link_64.hpp"
#include "default_link_8.hpp"

namespace flexcond::scenes {

template <int NM>
body::FlexibleBodyModel<NM, double> default_link() {
  if constexpr (NM == 0) return flexcond_bodies::default_link_0();
  else if constexpr (NM == 1) return flexcond_bodies::default_link_1();
  else if constexpr (NM == 2) return flexcond_bodies::default_link_2();
  else if constexpr (NM == 4) return flexcond_bodies::default_link_4();
  else if constexpr (NM == 8) return flexcond_bodies::default_link_8();
  else if constexpr (NM == 16) return flexcond_bodies::default_link_16();
  else if constexpr (NM == 32) return flexcond_bodies::default_link_32();
  else return flexcond_bodies::default_link_64();
}
template body::FlexibleBodyModel<0, double> default_link<0>();
template body::FlexibleBodyModel<1, double> default_link<1>();
template body::FlexibleBodyModel<2, double> default_link<2>();
template body::FlexibleBodyModel<4, double> default_link<4>();
template body::FlexibleBodyModel<8, double> default_link<8>();
template body::FlexibleBodyModel<16, double> default_link<16>();
template body::FlexibleBodyModel<32, double> default_link<32>();
template body::FlexibleBodyModel<64, double> default_link<64>();

}  // namespace flexcond::scenes
