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
  explicit TokenReader(std::FILE* f) noexcept : f_(f) {}
  /// The next token into buf (at most n - 1 characters); false at the end of the file or when
  /// the token is longer than that.
  bool next(char* buf, std::size_t n) noexcept {
    int c = std::fgetc(f_);
    while (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
      if (c == '\n') ++line_;
      c = std::fgetc(f_);
    }
    if (c == EOF) return false;
    token_line_ = line_;
    std::size_t k = 0;
    while (c != EOF && c != ' ' && c != '\t' && c != '\r' && c != '\n') {
      if (k + 1 >= n) return false;
      buf[k++] = static_cast<char>(c);
      c = std::fgetc(f_);
    }
    buf[k] = '\0';
    if (c == '\n') ++line_;  // the newline after the token belongs to the next token's count
    return true;
  }
  int line() const noexcept { return token_line_; }

 private:
  std::FILE* f_;
  int line_ = 1, token_line_ = 1;
};

inline bool parse_double(const char* s, double& out) noexcept {
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s, &end);
  return end != s && *end == '\0' && errno != ERANGE;
}
inline bool parse_int(const char* s, long& out) noexcept {
  char* end = nullptr;
  errno = 0;
  out = std::strtol(s, &end, 10);
  return end != s && *end == '\0' && errno != ERANGE;
}
}  // namespace detail

/// Loads the body file at `path` into `out` (NM modes; the file must hold NM modes and at most
/// max_attachment_nodes nodes). On any error `out` is unchanged and the status says why.
template <int NM>
BodyFileStatus load_body_file(const char* path, FlexibleBodyModel<NM, double>& out) noexcept {
  BodyFileStatus st;
  std::FILE* f = std::fopen(path, "r");
  if (!f) {
    std::snprintf(st.message, sizeof st.message, "flexcond: cannot open body file %s: %s", path, std::strerror(errno));
    return st;
  }
  detail::TokenReader in(f);
  char tok[64];
  const auto fail = [&](const char* what, const char* found) {
    std::snprintf(st.message, sizeof st.message, "flexcond: body file %s, line %d: %s%s%s", path, in.line(), what,
                  found ? ", found " : "", found ? found : "");
    std::fclose(f);
    return st;
  };
  // The header: each key and its integer value.
  long version = 0, modes = 0, nodes = 0, count = 0;
  const auto header = [&](const char* key, long& value) {
    if (!in.next(tok, sizeof tok) || std::strcmp(tok, key) != 0) return false;
    return in.next(tok, sizeof tok) && detail::parse_int(tok, value);
  };
  if (!header("flexcond-body", version)) return fail("not a flexcond body file (expected 'flexcond-body <version>')", nullptr);
  if (version != body_format_version) {
    std::snprintf(tok, sizeof tok, "version %ld", version);
    return fail("this flexcond reads body files of version 1", tok);
  }
  if (!header("modes", modes)) return fail("expected 'modes <count>'", nullptr);
  if (modes != NM) {
    std::snprintf(tok, sizeof tok, "%ld modes", modes);
    char what[96];
    std::snprintf(what, sizeof what, "the body has another mode count than the model type asks for (%d)", NM);
    return fail(what, tok);
  }
  if (!header("nodes", nodes) || nodes < 0) return fail("expected 'nodes <count>'", nullptr);
  if (nodes > max_attachment_nodes) {
    std::snprintf(tok, sizeof tok, "%ld nodes", nodes);
    return fail("more attachment nodes than FLEXCOND_MAX_ATTACHMENT_NODES; define it higher", tok);
  }
  if (!header("values", count)) return fail("expected 'values <count>'", nullptr);
  if (count != body_value_count(NM, static_cast<int>(nodes))) {
    std::snprintf(tok, sizeof tok, "%ld", count);
    return fail("the value count does not match the modes and nodes", tok);
  }
  if (!in.next(tok, sizeof tok) || std::strcmp(tok, "checksum") != 0 || !in.next(tok, sizeof tok))
    return fail("expected 'checksum <16 hex digits>'", nullptr);
  char* end = nullptr;
  const std::uint64_t checksum = std::strtoull(tok, &end, 16);
  if (end == tok || *end != '\0') return fail("expected 'checksum <16 hex digits>'", tok);

  // The fields, into a copy: `out` changes only when everything checked.
  FlexibleBodyModel<NM, double> m;
  for (long k = 0; k < nodes; ++k) m.nodes.push_back({});
  bool good = true;
  const char* expected = nullptr;
  for_each_body_field(m, [&](const char* name, double* p, int n) {
    if (!good) return;
    if (!in.next(tok, sizeof tok) || std::strcmp(tok, name) != 0) {
      good = false;
      expected = name;
      return;
    }
    for (int i = 0; i < n; ++i) {
      if (!in.next(tok, sizeof tok) || !detail::parse_double(tok, p[i])) {
        good = false;
        expected = name;
        return;
      }
    }
  });
  if (!good) {
    char what[96];
    std::snprintf(what, sizeof what, "expected field '%s' with its values", expected);
    return fail(what, tok[0] ? tok : nullptr);
  }
  if (!in.next(tok, sizeof tok) || std::strcmp(tok, "end") != 0) return fail("expected 'end' after the last field", nullptr);
  const std::uint64_t h = body_checksum(m);
  if (h != checksum) {
    std::snprintf(tok, sizeof tok, "%016" PRIx64, h);
    return fail("checksum mismatch: the values are not those written (file changed or damaged); computed", tok);
  }
  std::fclose(f);
  out = m;
  st.ok = true;
  return st;
}

}  // namespace flexcond::body
