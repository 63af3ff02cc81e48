// Shipping a reduced body: the body file and the generated header reproduce the model the set-up
// wing made, bit for bit, and every damaged or mismatched file is refused with a message that
// names the file, the line and what is wrong, leaving the caller's model as it was.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "flexcond/body/body_file.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/reduction/body_export.hpp"
#include "flexcond/scenes/default_link.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "default_link_8.hpp"
#include "support/body_values.hpp"
#include "support/check_untouched.hpp"

using namespace flexcond;

namespace {
std::string temp_path(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "flexcond_test_body_file";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}
std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

/// Loads path into a model filled with a sentinel; on failure the model must keep the sentinel.
template <int NM>
body::BodyFileStatus load_into_sentinel(const std::string& path, bool& untouched) {
  // Every field set (a default-constructed model leaves Eigen's storage uninitialised, which
  // need not compare equal to its copy), then a mass no file here holds.
  body::FlexibleBodyModel<NM, double> m = body::fixed_model<NM>(scenes::reduce_link({}, NM));
  m.mass = 123.0;
  const body::FlexibleBodyModel<NM, double> before = m;
  const body::BodyFileStatus st = body::load_body_file<NM>(path.c_str(), m);
  untouched = test::same_body_values(m, before);
  return st;
}
}  // namespace

TEST_CASE("a body file reloads the reduced body bit for bit, flexible and rigid") {
  scenes::LinkSpec spec;
  spec.damping_ratio = 0.01;  // every field non-trivial
  const body::ReducedBody r8 = scenes::reduce_link(spec, 8);
  const std::string path = temp_path("link8.fcbody");
  reduction::save_body_file(path, r8);
  body::FlexibleBodyModel<8, double> m8;
  const body::BodyFileStatus st = body::load_body_file<8>(path.c_str(), m8);
  REQUIRE_MESSAGE(st.ok, st.message);
  CHECK(test::same_body_values(m8, body::fixed_model<8>(r8)));
  CHECK(test::same_body_values(m8, r8));
  CHECK(body::body_checksum(m8) == body::body_checksum(r8));
  // The fixed-size model back to the set-up wing's form: the same values.
  CHECK(test::same_body_values(reduction::to_reduced_body(m8), r8));
  // A rigid body has no modal fields at all.
  const body::ReducedBody r0 = scenes::reduce_link(spec, 0);
  const std::string path0 = temp_path("link0.fcbody");
  reduction::save_body_file(path0, r0);
  body::FlexibleBodyModel<0, double> m0;
  REQUIRE(body::load_body_file<0>(path0.c_str(), m0).ok);
  CHECK(test::same_body_values(m0, r0));
  CHECK(body::body_value_count(0, 2) == 23 + 2 * 12);
}

TEST_CASE("damaged, mismatched and missing body files are refused by name and line, the model untouched") {
  const body::ReducedBody r = scenes::reduce_link({}, 4);
  const std::string good = temp_path("good.fcbody");
  reduction::save_body_file(good, r);
  const std::string text = read_text(good);
  bool untouched = false;
  const auto refused = [&](const std::string& name, const std::string& content, const char* expect) {
    const std::string path = temp_path(name);
    write_text(path, content);
    const body::BodyFileStatus st = load_into_sentinel<4>(path, untouched);
    CHECK_FALSE(st.ok);
    CHECK_MESSAGE(std::string(st.message).find(expect) != std::string::npos, st.message);
    CHECK_MESSAGE(std::string(st.message).find(path) != std::string::npos, st.message);
    CHECK(untouched);
    return std::string(st.message);
  };
  // One value changed in its last hexadecimal digit: only the checksum can tell.
  {
    std::string damaged = text;
    const std::size_t at = damaged.find("\nJ0 ") + 4;
    const std::size_t p = damaged.find('p', at);  // the exponent of J0's first value
    REQUIRE(p != std::string::npos);
    damaged[p - 1] = damaged[p - 1] == '1' ? '2' : '1';
    refused("digit.fcbody", damaged, "checksum mismatch");
  }
  // Cut in the middle of a field: the line of the field that is short.
  {
    const std::size_t cut = text.find("\nJ2 ");
    const std::string msg = refused("cut.fcbody", text.substr(0, cut + 30), "expected field 'J2'");
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(cut) + 1, '\n'));
    CHECK_MESSAGE(msg.find("line " + std::to_string(line)) != std::string::npos, msg);
  }
  refused("version.fcbody", "flexcond-body 2\n" + text.substr(text.find('\n') + 1), "version 1, not 2");
  // A field one value short: its line, and the next field's name where a value belongs.
  {
    const std::size_t at = text.find("\nJ0 ");
    const std::size_t eol = text.find('\n', at + 1);
    const std::size_t last = text.rfind(' ', eol);
    const std::string msg = refused("short.fcbody", text.substr(0, last) + text.substr(eol), "expected field 'J0'");
    CHECK_MESSAGE(msg.find("found max_frequency") != std::string::npos, msg);
  }
  refused("long.fcbody", text.substr(0, text.find("\nJ0 ") + 4) + std::string(80, '1') + text.substr(text.find("\nJ0 ") + 4),
          "longer than 63 characters");
  refused("trailing.fcbody", text + "end\n", "nothing may follow 'end'");
  {
    std::string inf = text;
    const std::size_t at = inf.find("\nJ0 ") + 4;
    inf.replace(at, inf.find(' ', at) - at, "inf");
    refused("inf.fcbody", inf, "expected field 'J0'");
  }
  {
    std::string sum = text;
    const std::size_t at = sum.find("checksum ") + 9;
    sum.insert(at, "0x");
    refused("checksum.fcbody", sum, "expected 'checksum <16 hex digits>'");
  }
  refused("junk.fcbody", "solid\n", "not a flexcond body file");
  refused("end.fcbody", text.substr(0, text.rfind("end")), "expected 'end'");
  // A file of 4 modes where the type asks for 8.
  {
    body::FlexibleBodyModel<8, double> m8;
    const body::BodyFileStatus st = body::load_body_file<8>(good.c_str(), m8);
    CHECK_FALSE(st.ok);
    CHECK_MESSAGE(std::string(st.message).find("4 modes") != std::string::npos, st.message);
  }
  {
    const body::BodyFileStatus st = load_into_sentinel<4>(temp_path("missing.fcbody"), untouched);
    CHECK_FALSE(st.ok);
    CHECK(std::string(st.message).find("cannot open") != std::string::npos);
    CHECK(untouched);
  }
  // The writer refuses what it cannot write exactly.
  body::ReducedBody bad = r;
  bad.omega2[2] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH_AS(reduction::save_body_file(temp_path("nan.fcbody"), bad), doctest::Contains("omega2"),
                       std::invalid_argument);
  bad = r;
  bad.H.pop_back();
  CHECK_THROWS_AS(reduction::save_body_file(temp_path("short.fcbody"), bad), std::invalid_argument);
  // A generated header must be C++: its name an identifier, its namespace a namespace name.
  CHECK_THROWS_WITH_AS(reduction::write_body_header(temp_path("x.hpp"), r, "class", "ns", "-"),
                       doctest::Contains("C++ identifier"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(reduction::write_body_header(temp_path("x.hpp"), r, "link", "a::", "-"),
                       doctest::Contains("namespace name"), std::invalid_argument);
  CHECK_NOTHROW(reduction::write_body_header(temp_path("x.hpp"), r, "link", "a::b", "two\nlines"));
  CHECK(read_text(temp_path("x.hpp")).find("\nlines") == std::string::npos);
}

TEST_CASE("the generated header (flexcond-reduce at build time) is the default link, and so is its run") {
  const body::FlexibleBodyModel<8, double> in_process = scenes::make_link<8>({});
  const body::FlexibleBodyModel<8, double> shipped = flexcond_bodies::default_link_8();
  CHECK(test::same_body_values(shipped, in_process));
  CHECK(body::body_checksum(shipped) == flexcond_bodies::default_link_8_checksum);
  // The file written beside it by the same command.
  body::FlexibleBodyModel<8, double> loaded;
  const body::BodyFileStatus st = body::load_body_file<8>(FLEXCOND_DEFAULT_LINK_8_FILE, loaded);
  REQUIRE_MESSAGE(st.ok, st.message);
  CHECK(test::same_body_values(loaded, in_process));
  // The ten-link pendulum from each model, 0.1 s of generalized-alpha at 1 ms: the same motion.
  const auto run = [](const body::FlexibleBodyModel<8, double>& link) {
    const auto scene = scenes::make_pendulum_chain<10, 8>(link);
    using SceneT = std::decay_t<decltype(scene)>;
    system::SceneData<SceneT> data(scene);
    system::State s = scenes::chain_initial_state(scene);
    integrators::GeneralizedAlpha<SceneT> ga(scene);
    for (int i = 0; i < 100; ++i) REQUIRE(ga.step(scene, data, s, 1e-3).status == Status::ok);
    return s;
  };
  // Bit-identical models and the same code: the same state, bit for bit.
  const auto a = run(in_process), b = run(shipped);
  CHECK(test::untouched(a, b));
}

TEST_CASE("scenes::default_link<NM>() is the shipped body (flexcond::default_links), bit for bit the in-process link") {
  // The run-time wing's default link comes from the generated headers compiled into
  // flexcond::default_links; the set-up wing's make_link reduces the same spec in process.
  const auto check = [](auto nm) {
    constexpr int NM = decltype(nm)::value;
    CAPTURE(NM);
    CHECK(test::same_body_values(scenes::default_link<NM>(), scenes::make_link<NM>({})));
  };
  check(std::integral_constant<int, 0>{});
  check(std::integral_constant<int, 1>{});
  check(std::integral_constant<int, 2>{});
  check(std::integral_constant<int, 4>{});
  check(std::integral_constant<int, 8>{});
  check(std::integral_constant<int, 16>{});
  check(std::integral_constant<int, 32>{});
  check(std::integral_constant<int, 64>{});
}
