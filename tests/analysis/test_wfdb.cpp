// WFDB reading on records written here: formats 16 and 212, byte offsets with a MAT v4
// header, multiplexed files, gains and baselines, annotations (SKIP, AUX, NUM); and the
// bad-input cases: checksum, first value, sample count, unknown format, MAT header.
#include "analysis/ecg_csv.h"
#include "analysis/wfdb.h"
#include "core/errors.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>

using namespace ecgtwin::analysis;

namespace {

void put(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string le16(int v) {
  const auto u = static_cast<uint16_t>(static_cast<int16_t>(v));
  return std::string{static_cast<char>(u & 0xff), static_cast<char>(u >> 8)};
}

// Two signals, 4 samples, frame-interleaved int16.
const int a[4] = {10, -20, 300, -32000}, b[4] = {-1, 2, 1000, 5};

std::string data16() {
  std::string s;
  for (int i = 0; i < 4; ++i) s += le16(a[i]) + le16(b[i]);
  return s;
}

long sum(const int* v) { return v[0] + v[1] + v[2] + v[3]; }

std::string header(const std::string& rec, const std::string& file, const std::string& fmt, long n, long ck0) {
  return rec + " 2 500 " + std::to_string(n) + "\n" + file + " " + fmt + " 200(10)/mV 16 0 10 " +
         std::to_string(ck0) + " 0 I\n" + file + " " + fmt + " 1000/uV 16 0 -1 " + std::to_string(sum(b)) + " 0 v2\n";
}

} // namespace

TEST(AnalysisWfdb, Format16GainBaselineUnits) {
  put("w16.dat", data16());
  put("w16.hea", header("w16", "w16.dat", "16", 4, sum(a)));
  const Ecg e = read_wfdb_record("w16.hea");
  ASSERT_EQ(e.samples(), 4);
  ASSERT_EQ(e.leads.size(), 2u);
  EXPECT_EQ(e.leads[1], "V2");
  EXPECT_DOUBLE_EQ(e.fs_hz, 500);
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(e.mv(i, 0), (a[i] - 10) / 200.0);
    EXPECT_DOUBLE_EQ(e.mv(i, 1), b[i] / 1000.0 * 1e-3);
  }
}

TEST(AnalysisWfdb, Format212) {
  // Pack a and b (12-bit range) interleaved: a0 b0 a1 b1 ...
  const int v[8] = {10, -1, -20, 2, 300, 1000, -2000, 5};
  std::string s;
  for (int i = 0; i < 8; i += 2) {
    const unsigned x = v[i] & 0xfff, y = v[i + 1] & 0xfff;
    s += static_cast<char>(x & 0xff);
    s += static_cast<char>(((y >> 8) << 4) | (x >> 8));
    s += static_cast<char>(y & 0xff);
  }
  put("w212.dat", s);
  put("w212.hea", "w212 2 250 4\nw212.dat 212 100 12 0 10 -1710 0 a\nw212.dat 212 100 12 0 -1 1006 0 b\n");
  const Ecg e = read_wfdb_record("w212.hea");
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(e.mv(i, 0), v[2 * i] / 100.0);
    EXPECT_DOUBLE_EQ(e.mv(i, 1), v[2 * i + 1] / 100.0);
  }
}

TEST(AnalysisWfdb, MatV4Offset) {
  std::string mat;
  const int32_t h[5] = {30, 2, 4, 0, 4};
  mat.append(reinterpret_cast<const char*>(h), sizeof h);
  mat += std::string("val\0", 4) + data16();
  put("wmat.mat", mat);
  put("wmat.hea", header("wmat", "wmat.mat", "16x1+24", 4, sum(a)));
  EXPECT_DOUBLE_EQ(read_wfdb_record("wmat.hea").mv(2, 0), (300 - 10) / 200.0);
  const int32_t bad[5] = {30, 2, 5, 0, 4};
  put("wmatbad.mat", std::string(reinterpret_cast<const char*>(bad), sizeof bad) + std::string("val\0", 4) + data16());
  put("wmatbad.hea", header("wmatbad", "wmatbad.mat", "16x1+24", 4, sum(a)));
  EXPECT_THROW(read_wfdb_record("wmatbad.hea"), ecgtwin::FormatError);
}

TEST(AnalysisWfdb, BadInputIsFormatError) {
  put("wbad.dat", data16());
  auto message = [](const std::string& hea) {
    try {
      read_wfdb_record(hea);
    } catch (const ecgtwin::FormatError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  put("wck.hea", header("wck", "wbad.dat", "16", 4, sum(a) + 1));
  EXPECT_NE(message("wck.hea").find("checksum"), std::string::npos) << message("wck.hea");
  put("wn.hea", header("wn", "wbad.dat", "16", 5, sum(a)));
  EXPECT_NE(message("wn.hea").find("5 samples per signal"), std::string::npos) << message("wn.hea");
  put("wfmt.hea", header("wfmt", "wbad.dat", "310", 4, sum(a)));
  EXPECT_NE(message("wfmt.hea").find("unknown format 310"), std::string::npos) << message("wfmt.hea");
  put("wiv.hea", "wiv 2 500 4\nwbad.dat 16 200 16 0 11 0 0 I\nwbad.dat 16 200 16 0 -1 0 0 II\n");
  EXPECT_NE(message("wiv.hea").find("first sample"), std::string::npos) << message("wiv.hea");
  put("wcount.hea", "wcount 3 500 4\nwbad.dat 16 200 16 0 10\nwbad.dat 16 200 16 0 -1\n");
  EXPECT_NE(message("wcount.hea").find("declares 3 signals"), std::string::npos);
  put("wgain.hea", "wg 1 500 4\nwbad.dat 16 x200 16 0\n");
  EXPECT_NE(message("wgain.hea").find("wgain.hea:2: bad gain"), std::string::npos) << message("wgain.hea");
}

TEST(AnalysisWfdb, Annotations) {
  // N at 662, SKIP of 2000, t at 2662+300 with aux "x", p with NUM 3, end.
  auto word = [](int code, int len) { return le16((code << 10) | len); };
  std::string s = word(0, 0).substr(0, 0);
  s += word(59, 0) + le16(0) + le16(662) + word(1, 0);
  s += word(59, 0) + le16(0) + le16(2000) + word(27, 300) + word(63, 1) + "x" + std::string(1, '\0');
  s += word(24, 5) + word(60, 3) + word(0, 0);
  put("ann.ii", s);
  const auto an = read_wfdb_annotations("ann.ii");
  ASSERT_EQ(an.size(), 3u);
  EXPECT_EQ(an[0].sample, 662);
  EXPECT_EQ(an[0].symbol, "N");
  EXPECT_EQ(an[1].sample, 662 + 2000 + 300);
  EXPECT_EQ(an[1].symbol, "t");
  EXPECT_EQ(an[1].aux, "x");
  EXPECT_EQ(an[2].sample, 2967);
  EXPECT_EQ(an[2].symbol, "p");
  EXPECT_EQ(an[2].num, 3);
  put("ann.bad", word(59, 0) + le16(0));
  EXPECT_THROW(read_wfdb_annotations("ann.bad"), ecgtwin::FormatError);
}

TEST(AnalysisCsv, RoundTripAndErrors) {
  Ecg e;
  e.fs_hz = 1000;
  e.leads = {"I", "II"};
  e.mv.resize(3, 2);
  e.mv << 0.1, -0.2, 0.3, 0.4, 1.25, -1e-6;
  {
    std::ofstream out("rt.csv");
    write_ecg_csv(out, e);
  }
  const Ecg r = read_ecg_csv("rt.csv");
  EXPECT_DOUBLE_EQ(r.fs_hz, 1000);
  EXPECT_EQ(r.leads, e.leads);
  EXPECT_LT((r.mv - e.mv).cwiseAbs().maxCoeff(), 1e-12);
  put("bad1.csv", "time_ms,I\n0,1\n1,2,3\n");
  try {
    read_ecg_csv("bad1.csv");
    FAIL();
  } catch (const ecgtwin::FormatError& x) {
    EXPECT_NE(std::string(x.what()).find("bad1.csv:3:"), std::string::npos) << x.what();
  }
  put("bad2.csv", "t,I\n0,1\n1,2\n");
  EXPECT_THROW(read_ecg_csv("bad2.csv"), ecgtwin::FormatError);
  put("bad3.csv", "time_ms,I\n0,1\n1,2\n3,4\n");
  EXPECT_THROW(read_ecg_csv("bad3.csv"), ecgtwin::FormatError);
  EXPECT_THROW(read_ecg("x.edf"), ecgtwin::FormatError);
}
