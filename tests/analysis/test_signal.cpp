// Tests of src/analysis/signal: CFC coefficients against the J211 table, gain at the corner,
// zero phase, resampling, derivatives, alignment, integrals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "src/analysis/signal.h"
#include "src/core/error.h"
#include "src/core/time_history.h"
#include "src/core/units.h"

using namespace costa;
using namespace costa::analysis;

namespace {
const double kPi = units::kPi;

std::vector<double> sine(double f_hz, double fs_hz, std::size_t n) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = std::sin(2 * kPi * f_hz * static_cast<double>(i) / fs_hz);
  return x;
}
// Amplitude of the middle half of a filtered sine (away from the ends).
double middleAmplitude(const std::vector<double>& y) {
  double m = 0;
  for (std::size_t i = y.size() / 4; i < 3 * y.size() / 4; ++i) m = std::max(m, std::abs(y[i]));
  return m;
}
}  // namespace

TEST(Cfc, CoefficientsMatchTheJ211Table) {
  const CsvTable t = readCsv(COSTA_SOURCE_DIR "/src/analysis/data/cfc_filter_coefficients.csv");
  ASSERT_EQ(t.columns[0].size(), 16u);
  for (std::size_t r = 0; r < t.columns[0].size(); ++r) {
    const CfcCoefficients c = cfcCoefficients(t.columns[0][r], t.columns[1][r]);
    const double expected[5] = {t.columns[2][r], t.columns[3][r], t.columns[4][r], t.columns[5][r],
                                t.columns[6][r]};
    const double got[5] = {c.a0, c.a1, c.a2, c.b1, c.b2};
    for (int k = 0; k < 5; ++k)
      EXPECT_NEAR(got[k], expected[k], 1e-9 * std::max(1.0, std::abs(expected[k])))
          << "CFC " << t.columns[0][r] << " fs " << t.columns[1][r] << " coefficient " << k;
  }
}

TEST(Cfc, GainAtTheCornerFrequencyIsWithinJ211Tolerance) {
  // SAE J211-1 channel-class response: at f = CFC the gain is within +0.5/−1 dB, and at
  // F_H = 1.65·CFC about −3 dB (J211 band +0.5/−4 dB there). Measured by filtering sines.
  for (double cfc : {60.0, 180.0, 600.0, 1000.0}) {
    const double fs = 20000.0;
    const std::size_t n = static_cast<std::size_t>(fs * 40.0 / cfc) + 2000;
    const double g_cfc = 20 * std::log10(middleAmplitude(cfcFilter(sine(cfc, fs, n), cfc, fs)));
    EXPECT_LE(g_cfc, 0.5) << "CFC " << cfc;
    EXPECT_GE(g_cfc, -1.0) << "CFC " << cfc;
    const double g_h = 20 * std::log10(middleAmplitude(cfcFilter(sine(1.65 * cfc, fs, n), cfc, fs)));
    EXPECT_LE(g_h, 0.5 - 3.0) << "CFC " << cfc;
    EXPECT_GE(g_h, -4.0 - 3.0) << "CFC " << cfc;
    // Measured gain equals the analytic |H(e^{jωT})|² of the coefficients (to 0.02 dB).
    const CfcCoefficients c = cfcCoefficients(cfc, fs);
    EXPECT_NEAR(g_cfc, 20 * std::log10(cfcGain(c, cfc, fs)), 0.02);
    EXPECT_NEAR(g_h, 20 * std::log10(cfcGain(c, 1.65 * cfc, fs)), 0.02);
    // 2-pole Butterworth corner at 2.0775·CFC: −3.01 dB per pass, −6.02 dB for both.
    EXPECT_NEAR(20 * std::log10(cfcGain(c, 2.0775 * cfc, fs)), -6.0206, 0.01);
    EXPECT_NEAR(cfcGain(c, 0.0, fs), 1.0, 1e-12);
  }
}

TEST(Cfc, ForwardBackwardHasZeroPhaseAndUnitDcGain) {
  // A low-frequency sine keeps its zero crossings (no lag); a constant is unchanged.
  const double fs = 10000.0;
  const std::vector<double> x = sine(20.0, fs, 5000);
  const std::vector<double> y = cfcFilter(x, 180.0, fs);
  // peak of the 3rd half-wave at sample 1250 + 1000 = 2250 (period 500 samples)
  std::size_t imax = 2000;
  for (std::size_t i = 2000; i < 2500; ++i)
    if (y[i] > y[imax]) imax = i;
  EXPECT_EQ(imax, 2125u);
  const std::vector<double> k = cfcFilter(std::vector<double>(100, 3.5), 60.0, fs);
  for (double v : k) EXPECT_NEAR(v, 3.5, 1e-12);
}

TEST(Cfc, RejectsCornerAboveNyquist) {
  EXPECT_THROW(cfcCoefficients(1000.0, 4000.0), InputError);
  EXPECT_THROW(cfcCoefficients(-1.0, 10000.0), InputError);
}

// cfcFilterAtOwnTimes: a uniform record gives cfcFilter exactly; a jittered record of a slow
// signal (10 Hz, far below CFC 180's corner) comes back at its own times with the signal's
// values (gain 1 in the pass band, zero phase); a short record is returned unchanged.
TEST(Cfc, FilterAtOwnTimesIsTheFilterOnAUniformRecordAndKeepsJitteredSampleTimes) {
  Series u;
  for (int i = 0; i <= 400; ++i) {
    u.t.push_back(1e-4 * i);
    u.y.push_back(i == 200 ? 1.0 : 0.0);  // an impulse: every coefficient matters
  }
  const Series a = cfcFilterAtOwnTimes(u, 180.0), b = cfcFilter(u, 180.0);
  ASSERT_EQ(a.y.size(), b.y.size());
  for (std::size_t i = 0; i < a.y.size(); ++i) EXPECT_NEAR(a.y[i], b.y[i], 1e-12) << i;

  Series j;
  for (int i = 0; i <= 1000; ++i) {
    const double t = 1e-4 * i + (i % 3 == 1 ? 3e-6 : 0.0);  // jitter of a few solver steps
    j.t.push_back(t);
    j.y.push_back(std::sin(2.0 * kPi * 10.0 * t));
  }
  const Series f = cfcFilterAtOwnTimes(j, 180.0);
  ASSERT_EQ(f.t, j.t);
  for (std::size_t i = 50; i + 50 < f.y.size(); ++i) EXPECT_NEAR(f.y[i], j.y[i], 2e-3) << i;

  Series shortRecord{{0.0, 1e-4, 2e-4}, {1.0, 5.0, 2.0}, "f", "N"};
  EXPECT_EQ(cfcFilterAtOwnTimes(shortRecord, 180.0).y, shortRecord.y);
}

TEST(Signal, ResampleInterpolatesLinearly) {
  Series s{{0.0, 1.0, 3.0}, {0.0, 2.0, 6.0}, "a", "N"};
  const Series r = resample(s, 0.5);
  ASSERT_EQ(r.size(), 7u);
  EXPECT_DOUBLE_EQ(r.y[1], 1.0);
  EXPECT_DOUBLE_EQ(r.y[3], 3.0);
  EXPECT_DOUBLE_EQ(r.y[6], 6.0);
  EXPECT_NEAR(uniformSampleRate(r.t), 2.0, 1e-12);
  EXPECT_THROW(uniformSampleRate(s.t), InputError);
  // times printed with 6 significant digits (steps 1e-5 s near 0.1234 s) still count as uniform
  std::vector<double> printed;
  for (int i = 0; i < 100; ++i) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", 0.1234 + i * 1e-5);
    printed.push_back(std::atof(b));
  }
  EXPECT_NEAR(uniformSampleRate(printed), 1e5, 1e5 * 1e-3);
}

TEST(Signal, DerivativesOfPolynomialsAreExact) {
  // y = t² → 2t exactly with 2nd-order stencils; y = t⁴ → 4t³ exactly with the 5-point formula
  // inside (its error term is the 5th derivative).
  const double dt = 0.01;
  std::vector<double> y2, y4;
  for (int i = 0; i < 50; ++i) {
    const double t = i * dt;
    y2.push_back(t * t);
    y4.push_back(t * t * t * t);
  }
  const std::vector<double> d2 = derivative(y2, dt);
  for (int i = 0; i < 50; ++i) EXPECT_NEAR(d2[i], 2 * i * dt, 1e-10);
  const std::vector<double> d4 = derivative5(y4, dt);
  for (int i = 2; i < 48; ++i) EXPECT_NEAR(d4[i], 4 * std::pow(i * dt, 3), 1e-10);
}

TEST(Signal, OnsetAlignmentAndIntegrals) {
  Series a{{0, 1, 2, 3, 4}, {0, 0, 1, 2, 0}, "a", "N"};
  EXPECT_DOUBLE_EQ(onsetTime(a, 0.25), 1.5);
  Series b = shifted(a, 1.0);
  EXPECT_DOUBLE_EQ(onsetTime(b, 0.25), 2.5);
  const std::vector<Series> al = alignOnsets({a, b}, 0.25);
  EXPECT_DOUBLE_EQ(onsetTime(al[0], 0.25), 2.0);
  EXPECT_DOUBLE_EQ(onsetTime(al[1], 0.25), 2.0);
  EXPECT_DOUBLE_EQ(integral(a), 0.5 + 1.5 + 1.0);
  EXPECT_DOUBLE_EQ(cumulativeIntegral(a).y.back(), 3.0);
  Series z{{0, 1}, {0, 0}, "z", "N"};
  EXPECT_THROW(onsetTime(z, 0.1), InputError);
}
