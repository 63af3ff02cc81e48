// What stepping a scene costs a unit to compile, case by case (docs/development.md, "Shared
// instantiations"): FC_CASE selects what the unit instantiates for the ten-link 4-mode chain.
//   1 the headers, a SceneData and a State only
//   2 generalized-alpha's step
//   3 the same with GeneralizedAlpha<Chain> declared extern (FLEXCOND_EXTERN_INTEGRATORS)
//   4 all three integrators (FLEXCOND_INSTANTIATE_INTEGRATORS)
//   5 generalized-alpha on the ten-link chain and on a five-link chain of the same link
//   6 generalized-alpha on the ten-link chains with 4 and with 8 modes
//   7 generalized-alpha with the dense conventional solver instead of the structured one
// Compiled with -c only; never linked.
#include "flexcond/integrators/instantiate.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/solvers/conventional.hpp"

#ifndef FC_CASE
#define FC_CASE 2
#endif

using namespace flexcond;

template <int N, int NM>
using Chain = scenes::PendulumChain<N, NM>;
using Chain10 = Chain<10, 4>;

#if FC_CASE == 3
FLEXCOND_EXTERN_INTEGRATORS(Chain10)
#endif

#if FC_CASE == 4
FLEXCOND_INSTANTIATE_INTEGRATORS(Chain10)
#elif FC_CASE == 5
template class integrators::GeneralizedAlpha<Chain10>;
template class integrators::GeneralizedAlpha<Chain<5, 4>>;
#elif FC_CASE == 6
template class integrators::GeneralizedAlpha<Chain10>;
template class integrators::GeneralizedAlpha<Chain<10, 8>>;
#else
int step_once(const Chain10& scene, system::State<Chain10>& s) {
  system::SceneData<Chain10> data(scene);
#if FC_CASE == 1
  return static_cast<int>(s.q.size()) + static_cast<int>(sizeof(data));
#elif FC_CASE == 7
  integrators::GeneralizedAlpha<Chain10, solvers::Conventional<Chain10>> ga(scene);
  return static_cast<int>(ga.step(scene, data, s, 1e-3).status);
#else
  integrators::GeneralizedAlpha<Chain10> ga(scene);
  return static_cast<int>(ga.step(scene, data, s, 1e-3).status);
#endif
}
#endif
