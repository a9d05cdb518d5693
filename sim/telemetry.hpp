#pragma once
// Telemetry files: CSV with one header line and one row per tick. Every number is written as the
// shortest decimal that reads back to the same double (std::to_chars), so the file holds the
// exact bits of the run and its SHA-256 identifies the run (telemetry_sha256).
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace formsim::sim {

// Appends the shortest round-trip representation of v ("nan"/"inf" for non-finite values).
void append_number(std::string& out, double v);

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void update(const void* data, std::size_t size);
  void update(const std::string& s) { update(s.data(), s.size()); }
  // Feeds the bytes of a file; throws std::runtime_error naming it when it cannot be opened.
  void update_file(const std::string& path);
  std::string hex_digest();  // finishes the hash

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

std::string sha256_hex_of_file(const std::string& path);

class CsvWriter {
 public:
  CsvWriter(const std::string& path, std::vector<std::string> columns);
  // One row: the values of every column, in order.
  void row(const std::vector<double>& values);
  void row(const double* values, std::size_t count);
  void close();
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  std::string path_;
  std::vector<std::string> columns_;
  std::ofstream out_;
  std::string line_;
};

struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  // Index of a column; throws std::out_of_range naming the column and file when absent.
  std::size_t index(const std::string& column) const;
  bool has(const std::string& column) const;
  std::vector<double> column(const std::string& name) const;
  std::string source;
};

// A telemetry file that cannot be read as one: missing, a directory, empty, not numbers, ragged.
class TelemetryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads a telemetry file row by row (one row in memory: what a summary of a run of any length
// needs). The header is read by the constructor. Throws TelemetryError naming the file (and line).
class CsvReader {
 public:
  explicit CsvReader(const std::string& path);
  const std::vector<std::string>& columns() const { return columns_; }
  // Index of a column; throws std::out_of_range naming the column and file when absent.
  std::size_t index(const std::string& column) const;
  bool has(const std::string& column) const;
  // The next row into `row` (resized to the columns); false at the end of the file.
  bool next(std::vector<double>& row);
  std::size_t rows_read() const { return rows_; }
  const std::string& source() const { return path_; }

 private:
  std::string path_;
  std::ifstream in_;
  std::vector<std::string> columns_;
  std::string line_;
  std::size_t rows_ = 0;
};

// The whole file in memory (tests, small files; summaries stream with CsvReader). Throws
// TelemetryError naming the file (and line).
CsvTable read_csv(const std::string& path);

}  // namespace formsim::sim
