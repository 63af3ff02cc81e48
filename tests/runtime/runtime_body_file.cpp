// A shipped body on a run-time-only target: this program includes no set-up header
// (FLEXCOND_RUNTIME_ONLY), is compiled with -fno-exceptions -fno-rtti and links no set-up library
// (no FE, no Spectra). It takes the default link from the header flexcond-reduce generated at
// build time and from the body file written beside it, checks that the two agree value for value
// and with the header's checksum, and steps the ten-link pendulum with both for 0.2 s.
// (tests/body/test_body_file.cpp checks the same header against the in-process reduction.)
#include <cstdio>
#include <cstring>

#include "flexcond/body/body_file.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "default_link_8.hpp"
#include "support/body_values.hpp"

#if defined(__cpp_exceptions) || defined(__GXX_RTTI)
#error "this unit must be compiled with -fno-exceptions -fno-rtti"
#endif

using namespace flexcond;

namespace {
using Link = body::FlexibleBodyModel<8, double>;
using Chain = scenes::PendulumChain<10, 8>;

bool run(const Link& link, system::State<Chain>& s) {
  const Chain scene = scenes::make_pendulum_chain<10, 8>(link);
  system::SceneData<Chain> data(scene);
  s = scenes::chain_initial_state(scene);
  integrators::GeneralizedAlpha<Chain> ga(scene);
  for (int i = 0; i < 200; ++i) {
    const integrators::StepReport r = ga.step(scene, data, s, 1e-3);
    if (r.status != Status::ok) {
      std::printf("step %d: %s\n", i, to_string(r.status).data());
      return false;
    }
  }
  return true;
}
}  // namespace

int main() {
  const Link from_header = flexcond_bodies::default_link_8();
  Link from_file;
  const body::BodyFileStatus st = body::load_body_file<8>(FLEXCOND_DEFAULT_LINK_8_FILE, from_file);
  if (!st.ok) {
    std::printf("%s\n", st.message);
    return 1;
  }
  const std::uint64_t h = body::body_checksum(from_header);
  if (h != flexcond_bodies::default_link_8_checksum || body::body_checksum(from_file) != h) {
    std::printf("checksums differ: header data %016llx, header constant %016llx, file %016llx\n",
                static_cast<unsigned long long>(h), static_cast<unsigned long long>(flexcond_bodies::default_link_8_checksum),
                static_cast<unsigned long long>(body::body_checksum(from_file)));
    return 1;
  }
  if (!test::same_body_values(from_header, from_file)) {
    std::printf("the header's and the file's values differ\n");
    return 1;
  }
  system::State<Chain> a, b;
  if (!run(from_header, a) || !run(from_file, b)) return 1;
  const bool same = std::memcmp(a.q.data(), b.q.data(), sizeof(double) * Chain::nq) == 0 &&
                    std::memcmp(a.v.data(), b.v.data(), sizeof(double) * Chain::nv) == 0;
  std::printf("tip frame after 0.2 s: (%.9f, %.9f); header and file runs %s\n", a.position(9).x(), a.position(9).y(),
              same ? "identical" : "differ");
  if (!same || !(a.position(9).y() < -1e-2)) return 1;
  std::printf("runtime body file: ok\n");
  return 0;
}
