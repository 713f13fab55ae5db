// The array formats of io/: .igb, .npy and .dat. Round trips on generated arrays
// of random sizes (a fixed seed), every refusal naming the file, and the strict number
// rule of their text parts (core/parse_number.h).
#include "core/errors.h"
#include "io/dat.h"
#include "io/igb.h"
#include "io/npy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>

using namespace ecgtwin;

namespace {

void put(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

// The message of the FormatError that reading `path` with `read` throws ("" if none).
template <class F>
std::string refusal(F&& read) {
  try {
    read();
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}

// A 1024-byte .igb header holding `words`, then `body`.
std::string igb(const std::string& words, const std::string& body) {
  std::string h = words;
  h.resize(1024, ' ');
  return h + body;
}

} // namespace

TEST(Igb, RandomSeriesRoundTripBitIdentical) {
  std::mt19937 gen(7);
  for (int trial = 0; trial < 20; ++trial) {
    const long rows = 1 + long(gen() % 40), cols = 1 + long(gen() % 70);
    const Eigen::MatrixXf v = Eigen::MatrixXf::Random(rows, cols) * 100.0f;
    const TimeAxis t{std::ldexp(double(gen() % 2000) - 1000, -3), 0.25 * (1 + gen() % 16), rows};
    write_igb("arr.igb", v, t);
    const IgbSeries r = read_igb("arr.igb");
    ASSERT_EQ(r.data.rows(), rows);
    ASSERT_EQ(r.data.cols(), cols);
    EXPECT_TRUE(r.data == v) << "trial " << trial;
    EXPECT_EQ(r.times.start, t.start);
    EXPECT_EQ(r.times.step, t.step);
    EXPECT_EQ(r.times.count, rows);
    EXPECT_EQ(r.units, "mV");
    EXPECT_EQ(r.time_units, "ms");
  }
}

TEST(Igb, HeaderNumbersAreWholeWords) {
  const std::string body(8, '\0'); // 2 floats
  put("h.igb", igb("x:2 t:1 type:float", body));
  EXPECT_EQ(refusal([] { read_igb("h.igb"); }), "");
  for (const std::string bad : {"x:2x", "x:0", "x:-2", "x:99999999999999999999", "x:2.0"}) {
    put("h.igb", igb(bad + " t:1 type:float", body));
    const std::string m = refusal([] { read_igb("h.igb"); });
    EXPECT_NE(m.find("h.igb"), std::string::npos) << bad;
    EXPECT_NE(m.find("is not a positive count"), std::string::npos) << bad << ": " << m;
  }
  for (const std::string bad : {"org_t:1ms", "inc_t:nan", "inc_t:1e999", "org_t:"}) {
    put("h.igb", igb("x:2 t:1 type:float " + bad, body));
    EXPECT_NE(refusal([] { read_igb("h.igb"); }).find("is not a number"), std::string::npos) << bad;
  }
  put("h.igb", igb("x:2 t:1 type:float", body + "x"));
  EXPECT_NE(refusal([] { read_igb("h.igb"); }).find("more data"), std::string::npos);
  put("h.igb", igb("x:2 t:2 type:float", body));
  EXPECT_NE(refusal([] { read_igb("h.igb"); }).find("body ends in sample 1 of 2"), std::string::npos);
}

TEST(Npy, RandomMatricesRoundTripBitIdentical) {
  std::mt19937 gen(11);
  for (int trial = 0; trial < 20; ++trial) {
    const RowMatrix a = RowMatrix::Random(1 + long(gen() % 50), 1 + long(gen() % 50));
    { std::ofstream f("arr.npy", std::ios::binary); write_npy(f, a); }
    const RowMatrix r = read_npy("arr.npy");
    EXPECT_TRUE(r == a) << "trial " << trial;
  }
}

TEST(Npy, ShapeBeyondAnyFileIsRefusedNotAllocated) {
  for (const std::string shape : {"(99999999999999999999, 2)", "(4294967296, 4294967296)", "(4611686018427387904,)"}) {
    std::string h = "{'descr': '<f8', 'fortran_order': False, 'shape': " + shape + ", }";
    h.resize(117, ' ');
    h += '\n';
    put("big.npy", std::string("\x93NUMPY\x01\x00", 8) + char(h.size() & 0xff) + char(h.size() >> 8) + h);
    const std::string m = refusal([] { read_npy("big.npy"); });
    EXPECT_NE(m.find("big.npy"), std::string::npos) << shape;
    EXPECT_NE(m.find("too large"), std::string::npos) << shape << ": " << m;
  }
}

TEST(Dat, RandomValuesRoundTripWithNan) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-50, 500);
  Eigen::VectorXd v(200);
  for (Eigen::Index i = 0; i < v.size(); ++i)
    v[i] = gen() % 5 == 0 ? std::numeric_limits<double>::quiet_NaN() : std::round(u(gen) * 1e4) / 1e4;
  write_dat("arr.dat", v);
  const Eigen::VectorXd r = read_dat("arr.dat");
  ASSERT_EQ(r.size(), v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (std::isnan(v[i])) EXPECT_TRUE(std::isnan(r[i])) << i;
    else EXPECT_EQ(r[i], v[i]) << i; // 9 significant digits hold 4 decimals below 1000
}

TEST(Dat, OneWholeFiniteNumberPerLine) {
  put("ok.dat", "1.5\n  2 \r\n\n-1\t\n3e2\r\n");
  const Eigen::VectorXd r = read_dat("ok.dat");
  ASSERT_EQ(r.size(), 4);
  EXPECT_EQ(r[0], 1.5);
  EXPECT_EQ(r[1], 2);
  EXPECT_TRUE(std::isnan(r[2]));
  EXPECT_EQ(r[3], 300);
  for (const std::string bad : {"1 2", "1,5", "nan", "inf", "1e999", "x", "0x"}) {
    put("bad.dat", "4\n" + bad + "\n");
    EXPECT_EQ(refusal([] { read_dat("bad.dat"); }), "bad.dat:2: expected one finite number, got '" + bad + "'");
  }
}
