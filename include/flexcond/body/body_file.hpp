#pragma once
// Reading a body file: a reduced body written once by the set-up wing (flexcond-reduce,
// reduction/body_export.hpp) and loaded by a run-time-only program, with no FE, eigen-solver or
// set-up code and no exceptions. A text file, one field a line in the order of
// for_each_body_field, every value as a hexadecimal float (exact in both directions):
//
//   flexcond-body 1
//   modes 8
//   nodes 2
//   values 1175
//   checksum 9f3c...        FNV-1a of the values (body_checksum)
//   mass 0x1.f3333p+1
//   first_moment ...
//   ...
//   end
//
// Every error names the file, the line and what is wrong; on an error the model passed in is
// left as it was.
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "flexcond/body/body_values.hpp"

namespace flexcond::body {

/// What loading a body file did: ok, or the message (file, line, what).
struct BodyFileStatus {
  bool ok = false;
  char message[320] = {};
};

namespace detail {
/// Whitespace-separated tokens of a text file, with the line each starts on.
class TokenReader {
 public:
  static constexpr std::size_t capacity = 64;  ///< a token holds at most capacity - 1 characters
  explicit TokenReader(std::FILE* f) noexcept : f_(f) {}
  /// Reads the next token into token(); false at the end of the file (token() then empty) or for
  /// a token too long (too_long() then true, token() its first characters).
  bool next() noexcept {
    tok_[0] = '\0';
    int c = std::fgetc(f_);
    while (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
      if (c == '\n') ++line_;
      c = std::fgetc(f_);
    }
    if (c == EOF) return false;
    token_line_ = line_;
    std::size_t k = 0;
    while (c != EOF && c != ' ' && c != '\t' && c != '\r' && c != '\n') {
      if (k + 1 >= capacity) {
        tok_[k] = '\0';
        too_long_ = true;
        return false;
      }
      tok_[k++] = static_cast<char>(c);
      c = std::fgetc(f_);
    }
    tok_[k] = '\0';
    if (c == '\n') ++line_;  // the newline after the token belongs to the next token's count
    return true;
  }
  const char* token() const noexcept { return tok_; }
  bool too_long() const noexcept { return too_long_; }
  int line() const noexcept { return token_line_; }

 private:
  std::FILE* f_;
  char tok_[capacity] = {};
  bool too_long_ = false;
  int line_ = 1, token_line_ = 1;
};

/// A finite double; the writer writes nothing else. (ERANGE is not checked: the C library may set
/// it for an exactly written subnormal.)
inline bool parse_double(const char* s, double& out) noexcept {
  char* end = nullptr;
  out = std::strtod(s, &end);
  return end != s && *end == '\0' && std::isfinite(out);
}
inline bool parse_int(const char* s, long& out) noexcept {
  char* end = nullptr;
  errno = 0;
  out = std::strtol(s, &end, 10);
  return end != s && *end == '\0' && errno != ERANGE;
}
/// Exactly 16 lower-case hexadecimal digits.
inline bool parse_checksum(const char* s, std::uint64_t& out) noexcept {
  out = 0;
  for (int i = 0; i < 16; ++i) {
    const char c = s[i];
    const int d = c >= '0' && c <= '9' ? c - '0' : (c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1);
    if (d < 0) return false;
    out = (out << 4) | static_cast<std::uint64_t>(d);
  }
  return s[16] == '\0';
}
}  // namespace detail

/// Loads the body file at `path` into `out` (NM modes; the file must hold NM modes and at most
/// max_attachment_nodes nodes). On any error `out` is unchanged and the status says why. The file
/// is read into a model-sized temporary first (on the stack: about 118 KB at 32 modes).
template <int NM>
BodyFileStatus load_body_file(const char* path, FlexibleBodyModel<NM, double>& out) noexcept {
  BodyFileStatus st;
  std::FILE* f = std::fopen(path, "r");
  if (!f) {
    std::snprintf(st.message, sizeof st.message, "flexcond: cannot open body file %s: %s", path, std::strerror(errno));
    return st;
  }
  detail::TokenReader in(f);
  // What stopped the reading, for messages: the token found, the end of the file, or a token too long.
  const auto fail = [&](const char* what) {
    const char* found = in.too_long() ? ", found a token longer than 63 characters: " : (in.token()[0] ? ", found " : ", found the end of the file");
    std::snprintf(st.message, sizeof st.message, "flexcond: body file %s, line %d: %s%s%s", path, in.line(), what, found,
                  in.too_long() || in.token()[0] ? in.token() : "");
    std::fclose(f);
    return st;
  };
  char what[128];
  // The header: each key and its integer value.
  long version = 0, modes = 0, nodes = 0, count = 0;
  const auto header = [&](const char* key, long& value) {
    if (!in.next() || std::strcmp(in.token(), key) != 0) return false;
    return in.next() && detail::parse_int(in.token(), value);
  };
  if (!header("flexcond-body", version)) return fail("not a flexcond body file (expected 'flexcond-body <version>')");
  if (version != body_format_version) {
    std::snprintf(what, sizeof what, "this flexcond reads body files of version %d, not %ld", body_format_version, version);
    return fail(what);
  }
  if (!header("modes", modes)) return fail("expected 'modes <count>'");
  if (modes != NM) {
    std::snprintf(what, sizeof what, "the body has %ld modes, the model type asks for %d", modes, NM);
    return fail(what);
  }
  if (!header("nodes", nodes) || nodes < 0) return fail("expected 'nodes <count>'");
  if (nodes > max_attachment_nodes) {
    std::snprintf(what, sizeof what, "%ld attachment nodes, more than FLEXCOND_MAX_ATTACHMENT_NODES (%d); define it higher",
                  nodes, max_attachment_nodes);
    return fail(what);
  }
  if (!header("values", count)) return fail("expected 'values <count>'");
  if (count != body_value_count(NM, static_cast<int>(nodes))) {
    std::snprintf(what, sizeof what, "%ld values, but %d modes and %ld nodes have %d", count, NM, nodes,
                  body_value_count(NM, static_cast<int>(nodes)));
    return fail(what);
  }
  std::uint64_t checksum = 0;
  if (!in.next() || std::strcmp(in.token(), "checksum") != 0 || !in.next() ||
      !detail::parse_checksum(in.token(), checksum))
    return fail("expected 'checksum <16 hex digits>'");

  // The fields, into a copy: `out` changes only when everything checked.
  FlexibleBodyModel<NM, double> m = model_with_nodes<NM>(static_cast<int>(nodes));
  const char* bad = nullptr;
  for_each_body_field(m, [&](const char* name, double* p, int n) {
    if (bad) return;
    if (!in.next() || std::strcmp(in.token(), name) != 0) {
      bad = name;
      return;
    }
    for (int i = 0; i < n; ++i)
      if (!in.next() || !detail::parse_double(in.token(), p[i])) {
        bad = name;
        return;
      }
  });
  if (bad) {
    std::snprintf(what, sizeof what, "expected field '%s' with its values (finite numbers)", bad);
    return fail(what);
  }
  if (!in.next() || std::strcmp(in.token(), "end") != 0) return fail("expected 'end' after the last field");
  if (in.next() || in.too_long()) return fail("nothing may follow 'end'");
  const std::uint64_t h = body_checksum(m);
  if (h != checksum) {
    std::snprintf(what, sizeof what,
                  "checksum mismatch: the values are not those written (file changed or damaged); computed %016" PRIx64, h);
    std::snprintf(st.message, sizeof st.message, "flexcond: body file %s: %s", path, what);
    std::fclose(f);
    return st;
  }
  std::fclose(f);
  out = m;
  st.ok = true;
  return st;
}

}  // namespace flexcond::body
