#pragma once
// Sensor channels as CSV: a header line of column names, then one row of numbers a sample,
// 17 significant digits. Not for the step's own path: the file is written as rows arrive.
#include <cstdio>
#include <string>
#include <vector>

namespace flexcond::output {

class CsvWriter {
 public:
  CsvWriter(const std::string& path, const std::vector<std::string>& columns) : columns_(static_cast<int>(columns.size())) {
    f_ = std::fopen(path.c_str(), "w");
    if (!f_) {
      message_ = "cannot write " + path;
      return;
    }
    for (std::size_t i = 0; i < columns.size(); ++i) std::fprintf(f_, i ? ",%s" : "%s", columns[i].c_str());
    std::fprintf(f_, "\n");
  }
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  ~CsvWriter() {
    if (f_) std::fclose(f_);
  }

  /// One row of exactly as many values as columns; false (and message()) otherwise.
  bool row(const std::vector<double>& values) {
    if (!f_) return false;
    if (static_cast<int>(values.size()) != columns_) {
      message_ = "a row of " + std::to_string(values.size()) + " values for " + std::to_string(columns_) + " columns";
      return false;
    }
    for (std::size_t i = 0; i < values.size(); ++i) std::fprintf(f_, i ? ",%.17g" : "%.17g", values[i]);
    std::fprintf(f_, "\n");
    return true;
  }

  bool ok() const noexcept { return f_ && message_.empty(); }
  const std::string& message() const noexcept { return message_; }

 private:
  std::FILE* f_ = nullptr;
  int columns_ = 0;
  std::string message_;
};

}  // namespace flexcond::output
