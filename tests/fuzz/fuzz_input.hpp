#pragma once
// Shared by the fuzz targets: one fuzz input becomes the files a reader takes. The parts are
// separated by a line "=====" (missing parts are empty files) and written into a directory of this
// process's own, so a reader sees ordinary files with ordinary names. Every error a reader throws
// must be a std::invalid_argument whose message starts with "flexcond: " and names one of the
// files; anything else (another exception, a message naming nothing) stops the fuzzer as a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unistd.h>
#include <vector>

namespace flexcond::fuzz {

/// Set by fuzz_main.cpp (the run over the seed corpus without libFuzzer): every seed must be read
/// without error, so a seed that no longer parses fails its test.
inline bool seeds_must_load = false;

/// This process's scratch directory (made once).
inline const std::string& scratch_dir() {
  static const std::string dir = [] {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/flexcond_fuzz_XXXXXX";
    if (!mkdtemp(tmpl.data())) {
      std::perror("flexcond fuzz: mkdtemp");
      std::abort();
    }
    return tmpl;
  }();
  return dir;
}

/// The input cut at lines "=====" into exactly n parts (the rest empty; extra separators stay in
/// the last part).
inline std::vector<std::string_view> split_parts(const std::uint8_t* data, std::size_t size, std::size_t n) {
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  std::vector<std::string_view> parts;
  constexpr std::string_view sep = "\n=====\n";
  while (parts.size() + 1 < n) {
    const std::size_t at = rest.find(sep);
    if (at == std::string_view::npos) break;
    parts.push_back(rest.substr(0, at + 1));
    rest.remove_prefix(at + sep.size());
  }
  parts.push_back(rest);
  while (parts.size() < n) parts.emplace_back();
  return parts;
}

/// Writes `text` to scratch_dir()/name and returns the path.
inline std::string write_file(const std::string& name, std::string_view text) {
  const std::string path = scratch_dir() + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || std::fwrite(text.data(), 1, text.size(), f) != text.size() || std::fclose(f) != 0) {
    std::perror("flexcond fuzz: writing the input");
    std::abort();
  }
  return path;
}

/// A reader's error must name the library and one of the input files.
inline void check_message(const char* message) {
  const std::string_view m(message);
  if (m.rfind("flexcond: ", 0) != 0 || m.find(scratch_dir()) == std::string_view::npos) {
    std::fprintf(stderr, "flexcond fuzz: an error that does not name its file: %s\n", message);
    std::abort();
  }
}

/// Runs `read`; a std::invalid_argument is an expected rejection (its message checked), any other
/// exception a finding.
template <class F>
void expect_named_errors(F&& read) {
  try {
    read();
  } catch (const std::invalid_argument& e) {
    check_message(e.what());
    if (seeds_must_load) {
      std::fprintf(stderr, "flexcond fuzz: a seed does not load: %s\n", e.what());
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flexcond fuzz: a reader threw something other than invalid_argument: %s\n", e.what());
    std::abort();
  }
}

}  // namespace flexcond::fuzz
