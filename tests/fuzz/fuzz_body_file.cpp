// libFuzzer target: the body-file loader (body/body_file.hpp), run-time wing, noexcept. On an
// error the model passed in must be unchanged (bit for bit) and the message must name the file;
// a file whose only fault is its checksum is loaded again with the checksum the loader computed,
// so the fuzzer also reaches the fields and the success path.
#include <cinttypes>
#include <cstring>
#include <vector>

#include "flexcond/body/body_file.hpp"
#include "fuzz_input.hpp"

namespace {

constexpr int NM = 2;
using Model = flexcond::body::FlexibleBodyModel<NM, double>;

/// Every value of a model, in file order (a model's padding and unused node slots are not
/// values, so models are compared through these).
std::vector<double> values_of(Model m) {
  std::vector<double> v;
  flexcond::body::for_each_body_field(m, [&](const char*, double* p, int n) { v.insert(v.end(), p, p + n); });
  v.push_back(m.num_nodes());
  return v;
}

/// Loads `path` into a model filled with a sentinel; on failure the sentinel must be intact.
flexcond::body::BodyFileStatus load_checked(const std::string& path) {
  static Model sentinel = [] {
    Model m;
    m.mass = 1234.5;
    m.omega2.setConstant(42.0);
    return m;
  }();
  Model out = sentinel;
  const flexcond::body::BodyFileStatus st = flexcond::body::load_body_file<NM>(path.c_str(), out);
  if (!st.ok) {
    flexcond::fuzz::check_message(st.message);
    if (flexcond::fuzz::seeds_must_load) {
      std::fprintf(stderr, "flexcond fuzz: a seed does not load: %s\n", st.message);
      std::abort();
    }
    const std::vector<double> a = values_of(out), b = values_of(sentinel);
    if (a.size() != b.size() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) != 0) {
      std::fprintf(stderr, "flexcond fuzz: a failed load changed the model: %s\n", st.message);
      std::abort();
    }
  }
  return st;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  const std::string path = flexcond::fuzz::write_file("link.fcbody", text);
  const flexcond::body::BodyFileStatus st = load_checked(path);
  // "... computed 0123456789abcdef": put that checksum into the file and load again.
  const char* computed = std::strstr(st.message, "computed ");
  const std::size_t at = text.find("checksum ");
  if (!st.ok && computed && at != std::string::npos && text.size() >= at + 9 + 16) {
    text.replace(at + 9, 16, computed + 9, 16);
    const flexcond::body::BodyFileStatus again = load_checked(flexcond::fuzz::write_file("link.fcbody", text));
    if (!again.ok && std::strstr(again.message, "checksum mismatch")) {
      std::fprintf(stderr, "flexcond fuzz: the loader's own checksum does not match: %s\n", again.message);
      std::abort();
    }
  }
  return 0;
}
