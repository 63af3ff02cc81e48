// The per-step path allocates nothing, counted at the malloc level in an NDEBUG build: every
// integrator with every solver (projection, Baumgarte and both projection-mass options on) on the
// ten-link chain and the closed four-bar, the structured solver on a 100-link chain. An operator
// new counter alone would miss Eigen's buffers (aligned_malloc calls std::malloc), and Eigen's
// EIGEN_RUNTIME_NO_MALLOC assertion is an eigen_assert, gone under NDEBUG. So this executable (compiled with -DNDEBUG, no
// EIGEN_RUNTIME_NO_MALLOC) replaces every global operator new / new[] (plain, nothrow,
// align_val_t, align_val_t + nothrow) and interposes malloc, calloc, realloc, aligned_alloc,
// posix_memalign, memalign, valloc and pvalloc, forwarding to glibc's __libc_* entry points (the
// executable's definitions win over libc's for every caller, libstdc++ and libc included). The
// first test shows each path is counted, so a zero below means zero.
//
// ODR note: flexcond::setup and flexcond::kernels (linked in) are compiled without NDEBUG; the only
// inline code they share with this unit is Eigen's, whose asserts neither allocate nor count.
#include "support/malloc_counting.hpp"
#include "support/four_bar.hpp"

using namespace flexcond;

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
  const auto loop = test::rssr_four_bar(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(loop)>;
  const auto s = test::four_bar_square(loop, 2.0);  // the parallelogram moving, crank at 2 rad/s
  test::for_each_solver<SceneT>([&](auto tag) { check_all_integrators<typename decltype(tag)::type>(loop, s, 1e-4); });
}
