#pragma once
// Internal to flexcond::setup (not installed): line-by-line reading of FE text files with errors
// that name the file and the line.
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexcond::import::detail {

class LineReader {
 public:
  explicit LineReader(std::string path) : path_(std::move(path)), in_(path_) {
    if (!in_) throw std::invalid_argument("flexcond: cannot open '" + path_ + "'");
  }
  /// The next line (trailing CR and blanks cut); false at the end of the file.
  bool next(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++line_;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
    return true;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument("flexcond: " + path_ + ":" + std::to_string(line_) + ": " + what);
  }
  const std::string& path() const noexcept { return path_; }
  int line() const noexcept { return line_; }

 private:
  std::string path_;
  std::ifstream in_;
  int line_ = 0;
};

/// Fields of a line split at commas and/or blanks (empty fields of ",," dropped).
inline std::vector<std::string> fields(const std::string& line, bool commas) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    const bool sep = c == ' ' || c == '\t' || (commas && c == ',');
    if (sep) {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

inline double to_double(const LineReader& r, const std::string& s, const char* what) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0') r.fail(std::string(what) + " '" + s + "' is not a number");
  if (!std::isfinite(v)) r.fail(std::string(what) + " '" + s + "' is not finite");
  return v;
}

inline int to_int(const LineReader& r, const std::string& s, const char* what) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || v < -2147483647L || v > 2147483647L)
    r.fail(std::string(what) + " '" + s + "' is not an integer");
  return static_cast<int>(v);
}

inline std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

/// One matrix entry of a coordinate file, 1-based as read.
struct Entry {
  int row, col;
  double value;
  int line;
};

}  // namespace flexcond::import::detail
