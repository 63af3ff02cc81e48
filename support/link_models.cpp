// The one translation unit of the examples and tests that compiles the set-up wing for links:
// make_link<NM> for every mode count they use. Everything else includes only link_spec.hpp.
#include "flexcond/scenes/default_link.hpp"
#include "flexcond/scenes/flexible_link.hpp"
#include "flexcond/scenes/link_derived.hpp"

namespace flexcond::scenes {
template body::FlexibleBodyModel<0, double> make_link<0>(const LinkSpec&);
template body::FlexibleBodyModel<1, double> make_link<1>(const LinkSpec&);
template body::FlexibleBodyModel<2, double> make_link<2>(const LinkSpec&);
template body::FlexibleBodyModel<4, double> make_link<4>(const LinkSpec&);
template body::FlexibleBodyModel<8, double> make_link<8>(const LinkSpec&);
template body::FlexibleBodyModel<16, double> make_link<16>(const LinkSpec&);
template body::FlexibleBodyModel<32, double> make_link<32>(const LinkSpec&);
template body::FlexibleBodyModel<64, double> make_link<64>(const LinkSpec&);
template body::FlexibleBodyModel<120, double> make_link<120>(const LinkSpec&);  // every mode (study)

template <int NM>
body::FlexibleBodyModel<NM, double> default_link() {
  return make_link<NM>({});
}
template body::FlexibleBodyModel<0, double> default_link<0>();
template body::FlexibleBodyModel<2, double> default_link<2>();
template body::FlexibleBodyModel<4, double> default_link<4>();
template body::FlexibleBodyModel<8, double> default_link<8>();
template body::FlexibleBodyModel<16, double> default_link<16>();
template body::FlexibleBodyModel<32, double> default_link<32>();
template body::FlexibleBodyModel<64, double> default_link<64>();

template <int NM>
body::ModalGeometricStiffness<NM, double> default_link_geometric_stiffness() {
  return make_link_geometric_stiffness<NM>({});
}
template body::ModalGeometricStiffness<8, double> default_link_geometric_stiffness<8>();
}  // namespace flexcond::scenes
