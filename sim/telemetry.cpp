#include "sim/telemetry.hpp"

#include <openssl/evp.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace formsim::sim {

void append_number(std::string& out, double v) {
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  if (std::isinf(v)) {
    out += v > 0 ? "inf" : "-inf";
    return;
  }
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

struct Sha256::Impl {
  EVP_MD_CTX* ctx = nullptr;
};

Sha256::Sha256() : impl_(std::make_unique<Impl>()) {
  impl_->ctx = EVP_MD_CTX_new();
  if (!impl_->ctx || EVP_DigestInit_ex(impl_->ctx, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("SHA-256: cannot initialise the OpenSSL digest");
}

Sha256::~Sha256() { EVP_MD_CTX_free(impl_->ctx); }

void Sha256::update(const void* data, std::size_t size) { EVP_DigestUpdate(impl_->ctx, data, size); }

std::string Sha256::hex_digest() {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_DigestFinal_ex(impl_->ctx, md, &len);
  std::ostringstream s;
  for (unsigned int i = 0; i < len; ++i) s << std::hex << std::setw(2) << std::setfill('0') << static_cast<int>(md[i]);
  return s.str();
}

void Sha256::update_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open for hashing");
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    update(buf.data(), static_cast<std::size_t>(in.gcount()));
  }
}

std::string sha256_hex_of_file(const std::string& path) {
  Sha256 h;
  h.update_file(path);
  return h.hex_digest();
}

CsvWriter::CsvWriter(const std::string& path, std::vector<std::string> columns)
    : path_(path), columns_(std::move(columns)), out_(path, std::ios::binary | std::ios::trunc) {
  if (!out_) throw std::runtime_error(path + ": cannot create the telemetry file");
  std::string header;
  for (std::size_t i = 0; i < columns_.size(); ++i) header += (i ? "," : "") + columns_[i];
  header += '\n';
  out_ << header;
}

void CsvWriter::row(const std::vector<double>& values) { row(values.data(), values.size()); }

void CsvWriter::row(const double* values, std::size_t count) {
  if (count != columns_.size())
    throw std::logic_error(path_ + ": telemetry row has " + std::to_string(count) + " values for " +
                           std::to_string(columns_.size()) + " columns");
  line_.clear();
  for (std::size_t i = 0; i < count; ++i) {
    if (i) line_ += ',';
    append_number(line_, values[i]);
  }
  line_ += '\n';
  out_.write(line_.data(), static_cast<std::streamsize>(line_.size()));
}

void CsvWriter::close() {
  out_.close();
  if (!out_) throw std::runtime_error(path_ + ": error while writing the telemetry file");
}

std::size_t CsvTable::index(const std::string& column) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == column) return i;
  throw std::out_of_range(source + ": no column '" + column + "'");
}

bool CsvTable::has(const std::string& column) const {
  for (const auto& c : columns)
    if (c == column) return true;
  return false;
}

std::vector<double> CsvTable::column(const std::string& name) const {
  const std::size_t i = index(name);
  std::vector<double> out;
  out.reserve(rows.size());
  for (const auto& r : rows) out.push_back(r[i]);
  return out;
}

namespace {
// A cell for an error message: at most 40 characters, other bytes than printable ASCII as '?'
// (a binary file must not write raw bytes to the terminal).
std::string printable(const std::string& cell) {
  std::string out;
  for (char c : cell.substr(0, 40)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return cell.size() > 40 ? out + "..." : out;
}

// One cell as strtod reads it (nan/inf too). std::from_chars gives the same correctly rounded
// double without a copy; what it does not take whole (a leading '+' or blank, hex) goes to strtod.
bool parse_cell(const char* begin, const char* end, double& v) {
  if (begin == end) return false;
  const auto res = std::from_chars(begin, end, v);
  if (res.ec == std::errc() && res.ptr == end) return true;
  const std::string cell(begin, end);
  char* parsed_end = nullptr;
  v = std::strtod(cell.c_str(), &parsed_end);
  return parsed_end == cell.c_str() + cell.size();
}

}  // namespace

CsvReader::CsvReader(const std::string& path) : path_(path) {
  if (std::filesystem::is_directory(path)) throw TelemetryError(path + ": is a directory, not a telemetry file");
  in_.open(path, std::ios::binary);
  if (!in_) throw TelemetryError(path + ": cannot open the telemetry file");
  if (!std::getline(in_, line_)) throw TelemetryError(path + ": empty telemetry file");
  std::stringstream header(line_);
  for (std::string c; std::getline(header, c, ',');) columns_.push_back(c);
}

std::size_t CsvReader::index(const std::string& column) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == column) return i;
  throw std::out_of_range(path_ + ": no column '" + column + "'");
}

bool CsvReader::has(const std::string& column) const {
  return std::find(columns_.begin(), columns_.end(), column) != columns_.end();
}

bool CsvReader::next(std::vector<double>& row) {
  if (!std::getline(in_, line_)) return false;
  ++rows_;
  const std::size_t line_no = rows_ + 1;
  row.clear();
  const char* p = line_.data();
  const char* end = p + line_.size();
  while (p <= end) {
    const char* comma = p;
    while (comma < end && *comma != ',') ++comma;
    double v = 0.0;
    if (!parse_cell(p, comma, v))
      throw TelemetryError(path_ + ":" + std::to_string(line_no) + ": not a number: '" + printable(std::string(p, comma)) + "'");
    row.push_back(v);
    p = comma + 1;
  }
  if (row.size() != columns_.size())
    throw TelemetryError(path_ + ":" + std::to_string(line_no) + ": " + std::to_string(row.size()) + " values for " +
                         std::to_string(columns_.size()) + " columns");
  return true;
}

CsvTable read_csv(const std::string& path) {
  CsvReader r(path);
  CsvTable t;
  t.source = path;
  t.columns = r.columns();
  for (std::vector<double> row; r.next(row);) t.rows.push_back(row);
  return t;
}

}  // namespace formsim::sim
