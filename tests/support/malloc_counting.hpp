#pragma once
// Malloc-level allocation counting for NDEBUG test executables (test_no_allocation_ndebug.cpp,
// test_no_allocation_variants.cpp; the reasoning is in the first). This header DEFINES the
// replacements of every global operator new / delete and interposes the malloc family, so exactly
// one translation unit of an executable includes it. Also: the step counters and
// check_all_integrators(), which runs every integrator on a scene and checks zero allocations.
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
#include "flexcond/system/assembly.hpp"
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
[[maybe_unused]] void escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }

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
/// fresh ones; the real-time scheme) and Dormand-Prince on one scene and solver policy, with projection and Baumgarte
/// on (every branch of the step taken).
template <class Solver, class SceneT>
void check_all_integrators(const SceneT& scene, const test::StateOf<SceneT>& s0, double h_explicit) {
  INFO("solver " << std::string(Solver::name));
  // The integrators refuse a state off its joints (Options::assembly): start from s0 assembled at
  // its time (a driven joint fixes its pose there). Set-up code, outside every counting window;
  // assemble() works in double, and a float scene's s0 is consistent to float round-off.
  test::StateOf<SceneT> start = s0;
  const auto assembled = [&](test::StateOf<SceneT>& x) {
    if constexpr (std::is_same_v<typename SceneT::Scalar, double>) REQUIRE(system::assemble(scene, x).status == Status::ok);
  };
  assembled(start);
  typename integrators::RK4<SceneT, Solver>::Options ro;
  ro.baumgarte = {10.0, 10.0};
  integrators::RK4<SceneT, Solver> rk4(scene, ro);
  const Counted a = count_steps(scene, rk4, start, h_explicit);

  auto other = start;  // a state the integrator did not leave: forces the restart path
  other.v *= 0.5;
  other.t = 0.25;
  assembled(other);
  Counted b[3];  // projection masses held and factored once (default), fresh; the real-time scheme
  for (int variant = 0; variant < 3; ++variant) {
    using GA = integrators::GeneralizedAlpha<SceneT, Solver>;
    typename GA::Options go = variant == 2 ? GA::real_time() : typename GA::Options{};
    go.baumgarte = {10.0, 10.0};
    if (variant == 1) go.projection_masses = stabilization::ProjectionMasses::fresh;
    GA ga(scene, go);
    b[variant] = count_ga_with_restarts(scene, ga, start, other, 1e-3);
  }

  typename integrators::DormandPrince45<SceneT, Solver>::Options po;
  po.project = true;
  po.baumgarte = {10.0, 10.0};
  integrators::DormandPrince45<SceneT, Solver> dp(scene, po);
  const Counted c = count_dopri(scene, dp, start, h_explicit);

  MESSAGE(std::string(Solver::name) << ": allocations in 10 steps: RK4 " << a.allocations
                       << ", generalized-alpha (3 restarts) " << b[0].allocations << " (fresh projection "
                       << b[1].allocations << ", real-time scheme " << b[2].allocations << "), Dormand-Prince "
                       << c.allocations);
  CHECK(a.status == Status::ok);
  CHECK(b[0].status == Status::ok);
  CHECK(b[1].status == Status::ok);
  CHECK(b[2].status == Status::ok);
  CHECK(c.status == Status::ok);
  CHECK(a.allocations == 0);
  CHECK(b[0].allocations == 0);
  CHECK(b[1].allocations == 0);
  CHECK(b[2].allocations == 0);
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
