// The per-step path allocates nothing, counted at the malloc level in an NDEBUG build.
// test_no_allocation.cpp counts only the plain operator new and relies on Eigen's
// EIGEN_RUNTIME_NO_MALLOC assertion for Eigen's own buffers; that assertion is an eigen_assert,
// gone under NDEBUG (every Release build), and Eigen's aligned_malloc calls std::malloc, which
// no operator new replacement sees. Here this executable (compiled with -DNDEBUG, no
// EIGEN_RUNTIME_NO_MALLOC) replaces every global operator new / new[] (plain, nothrow,
// align_val_t, align_val_t + nothrow) and interposes malloc, calloc, realloc, aligned_alloc,
// posix_memalign, memalign, valloc and pvalloc, forwarding to glibc's __libc_* entry points (the
// executable's definitions win over libc's for every caller, libstdc++ and libc included). The
// first test shows each path is counted, so a zero below means zero.
//
// ODR note: link_models.cpp (the set-up unit linked in) is compiled without NDEBUG; the only
// inline code the two units can share is Eigen's, whose asserts neither allocate nor count.
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "flexcond/integrators/dopri5.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "support/placement.hpp"
#include "support/solver_list.hpp"
#include "support/state_of.hpp"

#ifndef NDEBUG
#error "test_no_allocation_ndebug must be compiled with NDEBUG (see tests/CMakeLists.txt)"
#endif
#ifdef EIGEN_RUNTIME_NO_MALLOC
#error "this test counts allocations itself; EIGEN_RUNTIME_NO_MALLOC must stay off"
#endif

// ------------------------------------------------------------------ counting allocators
namespace {
std::atomic<long> g_new{0};     // operator new / new[], every variant
std::atomic<long> g_malloc{0};  // malloc-family calls (from any caller: Eigen, libstdc++, libc)
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* __libc_memalign(std::size_t, std::size_t);
void* __libc_valloc(std::size_t);
void* __libc_pvalloc(std::size_t);

void* malloc(std::size_t n) noexcept {
  ++g_malloc;
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  ++g_malloc;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) noexcept {
  ++g_malloc;
  return __libc_realloc(p, n);
}
void free(void* p) noexcept { __libc_free(p); }
void* aligned_alloc(std::size_t alignment, std::size_t n) noexcept {
  ++g_malloc;
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) noexcept {
  ++g_malloc;
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, n);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
void* memalign(std::size_t alignment, std::size_t n) noexcept {
  ++g_malloc;
  return __libc_memalign(alignment, n);
}
void* valloc(std::size_t n) noexcept {
  ++g_malloc;
  return __libc_valloc(n);
}
void* pvalloc(std::size_t n) noexcept {
  ++g_malloc;
  return __libc_pvalloc(n);
}
}  // extern "C"

namespace {
void* counted_new(std::size_t n) noexcept {
  ++g_new;
  return __libc_malloc(n ? n : 1);
}
void* counted_new(std::size_t n, std::align_val_t al) noexcept {
  ++g_new;
  const std::size_t a = std::max(static_cast<std::size_t>(al), sizeof(void*));
  return __libc_memalign(a, n ? n : 1);
}
}  // namespace

// Every replaceable allocation function ([new.delete.single], [new.delete.array]); all memory
// comes from glibc's allocator, so every delete is __libc_free.
void* operator new(std::size_t n) {
  if (void* p = counted_new(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = counted_new(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_new(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_new(n); }
void* operator new(std::size_t n, std::align_val_t al) {
  if (void* p = counted_new(n, al)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t al) {
  if (void* p = counted_new(n, al)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept { return counted_new(n, al); }
void* operator new[](std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept { return counted_new(n, al); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }

using namespace flexcond;

namespace {
/// Allocations (operator new + malloc family) since construction; read before doctest allocates.
struct Window {
  long new0 = g_new.load(), malloc0 = g_malloc.load();
  long news() const { return g_new.load() - new0; }
  long mallocs() const { return g_malloc.load() - malloc0; }
  long total() const { return news() + mallocs(); }
};

/// Keeps the optimiser from eliding an allocation whose result is otherwise unused.
void escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }

struct Counted {
  long allocations = -1;
  Status status = Status::ok;
};

/// 10 fixed steps after one warm-up step (outside the window); no doctest macro inside.
template <class SceneT, class Integrator>
Counted count_steps(const SceneT& scene, Integrator& integrator, test::StateOf<SceneT> s, double h) {
  system::SceneData<SceneT> data(scene);
  Counted c;
  c.status = integrator.step(scene, data, s, h).status;
  if (c.status != Status::ok) return c;
  const Window w;
  for (int i = 0; i < 10 && c.status == Status::ok; ++i) c.status = integrator.step(scene, data, s, h).status;
  c.allocations = w.total();
  return c;
}

/// Generalized-alpha: 10 steps with three restarts inside the window: by reset() (4th step), by
/// handing it a state it did not leave (the prepared copy `other`, made before the window; 7th
/// step) and by going back to `s`, which it did not leave either (8th step).
template <class SceneT, class Solver>
Counted count_ga_with_restarts(const SceneT& scene, integrators::GeneralizedAlpha<SceneT, Solver>& ga, test::StateOf<SceneT> s,
                               test::StateOf<SceneT> other, double h) {
  system::SceneData<SceneT> data(scene);
  Counted c;
  c.status = ga.step(scene, data, s, h).status;
  if (c.status != Status::ok) return c;
  const Window w;
  for (int i = 0; i < 10 && c.status == Status::ok; ++i) {
    if (i == 3) ga.reset();
    c.status = ga.step(scene, data, i == 6 ? other : s, h).status;
  }
  c.allocations = w.total();
  return c;
}

/// Dormand-Prince: 10 accepted steps, each started with the previous suggestion.
template <class SceneT, class Solver>
Counted count_dopri(const SceneT& scene, integrators::DormandPrince45<SceneT, Solver>& dp, test::StateOf<SceneT> s, double h) {
  system::SceneData<SceneT> data(scene);
  Counted c;
  auto rep = dp.step(scene, data, s, h);
  c.status = rep.status;
  if (c.status != Status::ok) return c;
  const Window w;
  for (int i = 0; i < 10 && c.status == Status::ok; ++i) {
    rep = dp.step(scene, data, s, rep.h_next);
    c.status = rep.status;
  }
  c.allocations = w.total();
  return c;
}

/// RK4, generalized-alpha (with restarts; projecting with the step's factorisation and with
/// fresh ones) and Dormand-Prince on one scene and solver policy, with projection and Baumgarte
/// on (every branch of the step taken).
template <class Solver, class SceneT>
void check_all_integrators(const SceneT& scene, const test::StateOf<SceneT>& s0, double h_explicit) {
  INFO("solver " << std::string(Solver::name));
  typename integrators::RK4<SceneT, Solver>::Options ro;
  ro.baumgarte = {10.0, 10.0};
  integrators::RK4<SceneT, Solver> rk4(scene, ro);
  const Counted a = count_steps(scene, rk4, s0, h_explicit);

  auto other = s0;  // a state the integrator did not leave: forces the restart path
  other.v *= 0.5;
  other.t = 0.25;
  Counted b[2];  // projection masses held (default), fresh
  for (int fresh = 0; fresh < 2; ++fresh) {
    typename integrators::GeneralizedAlpha<SceneT, Solver>::Options go;
    go.baumgarte = {10.0, 10.0};
    go.projection_masses = fresh == 1 ? stabilization::ProjectionMasses::fresh : stabilization::ProjectionMasses::held;
    integrators::GeneralizedAlpha<SceneT, Solver> ga(scene, go);
    b[fresh] = count_ga_with_restarts(scene, ga, s0, other, 1e-3);
  }

  typename integrators::DormandPrince45<SceneT, Solver>::Options po;
  po.project = true;
  po.baumgarte = {10.0, 10.0};
  integrators::DormandPrince45<SceneT, Solver> dp(scene, po);
  const Counted c = count_dopri(scene, dp, s0, h_explicit);

  MESSAGE(std::string(Solver::name) << ": allocations in 10 steps: RK4 " << a.allocations
                       << ", generalized-alpha (3 restarts) " << b[0].allocations << " (fresh projection "
                       << b[1].allocations << "), Dormand-Prince " << c.allocations);
  CHECK(a.status == Status::ok);
  CHECK(b[0].status == Status::ok);
  CHECK(b[1].status == Status::ok);
  CHECK(c.status == Status::ok);
  CHECK(a.allocations == 0);
  CHECK(b[0].allocations == 0);
  CHECK(b[1].allocations == 0);
  CHECK(c.allocations == 0);
}

/// Every link in motion, so no step is trivially cheap: the chain's links turning about z.
template <class SceneT>
test::StateOf<SceneT> moving_chain(const SceneT& scene) {
  auto s = scenes::chain_initial_state(scene);
  // Link 0 turning at 1 rad/s about its pivot and every other link rigidly with it: consistent.
  for (int b = 0; b < SceneT::num_bodies; ++b) {
    s.v[SceneT::v_offset(b) + 5] = 1.0;
    s.v[SceneT::v_offset(b) + 1] = 1.0 * b;  // origin of link b at (b, 0, 0): v = omega x r
  }
  return s;
}
}  // namespace

TEST_CASE("the counters see every allocation path (so the zeros below can fail)") {
  {
    const Window w;
    Eigen::VectorXd v(64);  // Eigen's aligned_malloc -> std::malloc
    escape(v.data());
    v.setConstant(1.0);
    const long mallocs = w.mallocs(), news = w.news();
    MESSAGE("Eigen::VectorXd(64): " << mallocs << " malloc-family, " << news << " operator new");
    CHECK(mallocs + news >= 1);
    CHECK(v.sum() == 64.0);
  }
  {
    const Window w;
    Eigen::MatrixXd m = Eigen::MatrixXd::Identity(30, 30);
    escape(m.data());
    const Eigen::MatrixXd prod = m * m;  // a temporary and a result
    escape(const_cast<double*>(prod.data()));
    CHECK(w.total() >= 2);
  }
  {
    const Window w;
    std::vector<double> v(10, 1.0);  // std::allocator -> operator new
    escape(v.data());
    CHECK(w.news() == 1);
  }
  {
    struct alignas(64) Wide {
      double x[8];
    };
    const Window w;
    Wide* p = new Wide;  // operator new(size_t, align_val_t)
    escape(p);
    Wide* q = new (std::nothrow) Wide[3];  // new[](size_t, align_val_t, nothrow)
    escape(q);
    double* r = new (std::nothrow) double[3];  // new[](size_t, nothrow)
    escape(r);
    CHECK(w.news() == 3);
    CHECK(reinterpret_cast<std::uintptr_t>(p) % 64 == 0);
    delete p;
    delete[] q;
    delete[] r;
  }
  {
    const Window w;
    void* a = std::malloc(16);
    escape(a);
    void* b = std::calloc(4, 8);
    escape(b);
    a = std::realloc(a, 4096);
    escape(a);
    void* c = std::aligned_alloc(64, 128);
    escape(c);
    void* d = nullptr;
    CHECK(posix_memalign(&d, 64, 128) == 0);
    escape(d);
    const long n = w.mallocs();
    std::free(a);
    std::free(b);
    std::free(c);
    std::free(d);
    CHECK(n == 5);
  }
}

TEST_CASE("the counters see an allocation inside a library step (dense LU above Eigen's blocking size)") {
  // The README's documented exception: the conventional solver on a system above ~390 unknowns
  // (40 links x (8 + 5) = 520 here) goes through Eigen's blocked LU, whose scratch comes from
  // aligned_malloc -> malloc. That is invisible to an operator-new counter and, under NDEBUG, to
  // EIGEN_RUNTIME_NO_MALLOC; the malloc counter must see it. A WARN, not a CHECK: should the
  // dense solvers become allocation-free at this size, that is an improvement, not a failure.
  constexpr int NM = 2;
  const auto scene = scenes::make_pendulum_chain<40, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  static_assert(SceneT::nv + SceneT::nc > 400);
  integrators::RK4<SceneT, solvers::Conventional<SceneT>> rk4(scene);
  system::SceneData<SceneT> data(scene);
  auto s = moving_chain(scene);
  REQUIRE(rk4.step(scene, data, s, 1e-4).status == Status::ok);
  const Window w;
  const Status st = rk4.step(scene, data, s, 1e-4).status;
  const long news = w.news(), mallocs = w.mallocs();
  MESSAGE("conventional solver, 520 unknowns, one RK4 step: " << mallocs << " malloc-family, " << news
                                                               << " operator new");
  CHECK(st == Status::ok);
  WARN(mallocs > 0);
}

TEST_CASE("no allocation, malloc level, NDEBUG: ten-link chain, 4 modes, every integrator") {
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  const auto s0 = moving_chain(scene);
  check_all_integrators<solvers::CondensedStructured<SceneT>>(scene, s0, 1e-4);
  // The dense solvers stay below Eigen's blocking size here (150 and 110 unknowns).
  check_all_integrators<solvers::Conventional<SceneT>>(scene, s0, 1e-4);
  check_all_integrators<solvers::CondensedDense<SceneT>>(scene, s0, 1e-4);
}

TEST_CASE("no allocation, malloc level, NDEBUG: 100-link chain, 2 modes, condensed structured") {
  constexpr int NM = 2;
  const auto scene = scenes::make_pendulum_chain<100, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  const auto s0 = moving_chain(scene);
  check_all_integrators<solvers::CondensedStructured<SceneT>>(scene, s0, 1e-4);
}

TEST_CASE("no allocation, malloc level, NDEBUG: closed four-bar loop, every solver and integrator") {
  constexpr int NM = 4;
  const auto link = scenes::make_link<NM>({});
  joints::GroundAnchor<double> far_pivot;
  far_pivot.point = Vector3d(1.0, 0.0, 0.0);
  const auto loop = system::make_scene(
      boost::hana::make_tuple(link, link, link),
      boost::hana::make_tuple(joints::Revolute<joints::ground, 0>{0, 0, {}}, joints::Spherical<0, 1>{1, 0, {}},
                              joints::Spherical<1, 2>{1, 0, {}}, joints::Revolute<2, joints::ground>{1, 0, far_pivot}),
      boost::hana::make_tuple(effects::Gravity{}));
  using SceneT = std::decay_t<decltype(loop)>;
  auto s = system::initial_state(loop);
  const Matrix3d R[3] = {Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()).toRotationMatrix(), Matrix3d::Identity(),
                         Eigen::AngleAxisd(-M_PI / 2, Vector3d::UnitZ()).toRotationMatrix()};
  const Vector3d origin[3] = {Vector3d::Zero(), Vector3d(0, 1, 0), Vector3d(1, 1, 0)};
  test::place_bodies<SceneT>(s, R, origin);
  // The parallelogram moving: crank and rocker at 2 rad/s, coupler translating.
  s.v[SceneT::v_offset(0) + 5] = 2.0;
  s.v[SceneT::v_offset(2) + 5] = 2.0;
  s.v.segment<3>(SceneT::v_offset(1)) = Vector3d(-2.0, 0.0, 0.0);
  s.v.segment<3>(SceneT::v_offset(2)) = Vector3d(-2.0, 0.0, 0.0);
  test::for_each_solver<SceneT>([&](auto tag) { check_all_integrators<typename decltype(tag)::type>(loop, s, 1e-4); });
}
