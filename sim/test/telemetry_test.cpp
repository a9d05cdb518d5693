#include "sim/telemetry.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "vehicle/random.hpp"

namespace formsim::sim {
namespace {

TEST(Telemetry, NumbersRoundTripBitForBit) {
  // The CSV must carry the exact doubles: text → strtod must give the same bits.
  vehicle::Rng rng(5);
  for (int i = 0; i < 10000; ++i) {
    const double v = rng.gaussian() * std::pow(10.0, static_cast<int>(rng.uniform() * 40) - 20);
    std::string s;
    append_number(s, v);
    const double back = std::strtod(s.c_str(), nullptr);
    ASSERT_EQ(std::memcmp(&v, &back, sizeof v), 0) << s;
  }
  std::string s;
  append_number(s, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(s, "nan");
}

TEST(Telemetry, Sha256OfKnownMessage) {
  // FIPS 180-2 test vector: SHA-256("abc").
  Sha256 h;
  h.update("abc");
  EXPECT_EQ(h.hex_digest(), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Telemetry, WriteReadRoundTrip) {
  const std::string path = ::testing::TempDir() + "formsim_telemetry_test.csv";
  {
    CsvWriter w(path, {"tick", "x", "y"});
    w.row({0, 0.1, -2.5e-300});
    w.row({1, 1.0 / 3.0, 7});
    w.close();
  }
  const CsvTable t = read_csv(path);
  ASSERT_EQ(t.columns, (std::vector<std::string>{"tick", "x", "y"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1][1], 1.0 / 3.0);
  EXPECT_EQ(t.rows[0][2], -2.5e-300);
  EXPECT_THROW(t.index("z"), std::out_of_range);
  EXPECT_EQ(sha256_hex_of_file(path).size(), 64u);
  std::remove(path.c_str());
}

TEST(Telemetry, ReaderStreamsRowsAndReadsCellsAsStrtodDoes) {
  // GIVEN cells in the forms strtod takes (shortest round trip, nan, a '+' sign, a blank, hex)
  const std::string path = ::testing::TempDir() + "formsim_telemetry_reader_test.csv";
  {
    std::ofstream f(path, std::ios::binary);
    f << "tick,x\n0,0.1\n1,nan\n2,+1.5\n3, 2\n4,0x1p-3\n5,-2.5e-300\n";
  }
  // WHEN it is read row by row
  CsvReader r(path);
  EXPECT_EQ(r.columns(), (std::vector<std::string>{"tick", "x"}));
  EXPECT_EQ(r.index("x"), 1u);
  EXPECT_THROW(r.index("y"), std::out_of_range);
  std::vector<double> row, x;
  while (r.next(row)) x.push_back(row[1]);
  // THEN every value is strtod's (from_chars for the plain ones, strtod for the others)
  ASSERT_EQ(x.size(), 6u);
  EXPECT_EQ(r.rows_read(), 6u);
  EXPECT_EQ(x[0], std::strtod("0.1", nullptr));
  EXPECT_TRUE(std::isnan(x[1]));
  EXPECT_EQ(x[2], 1.5);
  EXPECT_EQ(x[3], 2.0);
  EXPECT_EQ(x[4], 0.125);
  EXPECT_EQ(x[5], -2.5e-300);
  std::remove(path.c_str());
}

TEST(Telemetry, ReaderNamesFileAndLineOfABadRow) {
  const std::string path = ::testing::TempDir() + "formsim_telemetry_bad_test.csv";
  {
    std::ofstream f(path, std::ios::binary);
    f << "tick,x\n0,1\n1,1x\n";
  }
  CsvReader r(path);
  std::vector<double> row;
  EXPECT_TRUE(r.next(row));
  try {
    r.next(row);
    FAIL() << "a cell that is not a number must throw";
  } catch (const TelemetryError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":3: not a number: '1x'");
  }
  {
    std::ofstream f(path, std::ios::binary);
    f << "tick,x\n0,1,2\n";
  }
  CsvReader ragged(path);
  try {
    ragged.next(row);
    FAIL() << "a ragged row must throw";
  } catch (const TelemetryError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":2: 3 values for 2 columns");
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace formsim::sim
