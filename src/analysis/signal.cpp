// costa/src/analysis/signal.cpp — see signal.h.
#include "src/analysis/signal.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numeric>

#include "src/core/error.h"
#include "src/core/units.h"

namespace costa::analysis {

CfcCoefficients cfcCoefficients(double cfc, double sample_rate_hz) {
  if (!(cfc > 0.0) || !(sample_rate_hz > 0.0))
    throw InputError("CFC filter: class and sample rate must be > 0 (got CFC " +
                     std::to_string(cfc) + ", " + std::to_string(sample_rate_hz) + " Hz)");
  // SAE J211-1 Appendix C: corner of one 2-pole pass at 2.0775·CFC [Hz], pre-warped.
  const double T = 1.0 / sample_rate_hz;                 // [s]
  const double wd = 2.0 * units::kPi * cfc * 2.0775;     // [rad/s]
  if (wd * T / 2.0 >= units::kPi / 2.0)
    throw InputError("CFC filter: CFC " + std::to_string(cfc) + " needs a sample rate above " +
                     std::to_string(2.0 * 2.0775 * cfc) + " Hz (got " +
                     std::to_string(sample_rate_hz) + " Hz)");
  const double wa = std::tan(wd * T / 2.0);
  const double s2 = std::sqrt(2.0);
  const double D = 1.0 + s2 * wa + wa * wa;
  CfcCoefficients c{};
  c.a0 = wa * wa / D;
  c.a1 = 2.0 * c.a0;
  c.a2 = c.a0;
  c.b1 = -2.0 * (wa * wa - 1.0) / D;
  c.b2 = (-1.0 + s2 * wa - wa * wa) / D;
  return c;
}

double cfcGain(const CfcCoefficients& c, double frequency_hz, double sample_rate_hz) {
  // H(z) = (a0 + a1 z^-1 + a2 z^-2) / (1 − b1 z^-1 − b2 z^-2), z = e^{jωT}; two passes → |H|².
  const std::complex<double> z1 = std::polar(1.0, -2.0 * units::kPi * frequency_hz / sample_rate_hz);
  const std::complex<double> z2 = z1 * z1;
  const std::complex<double> h = (c.a0 + c.a1 * z1 + c.a2 * z2) / (1.0 - c.b1 * z1 - c.b2 * z2);
  return std::norm(h);
}

namespace {
// One causal pass, started from the steady state of x[0] (DC gain of the section is 1).
void cfcPass(const CfcCoefficients& c, std::vector<double>& v) {
  if (v.empty()) return;
  double x1 = v[0], x2 = v[0], y1 = v[0], y2 = v[0];
  for (double& xi : v) {
    const double yi = c.a0 * xi + c.a1 * x1 + c.a2 * x2 + c.b1 * y1 + c.b2 * y2;
    x2 = x1;
    x1 = xi;
    y2 = y1;
    y1 = yi;
    xi = yi;
  }
}
}  // namespace

std::vector<double> cfcFilter(const std::vector<double>& x, double cfc, double sample_rate_hz) {
  const CfcCoefficients c = cfcCoefficients(cfc, sample_rate_hz);
  std::vector<double> v = x;
  cfcPass(c, v);  // forward
  std::reverse(v.begin(), v.end());
  cfcPass(c, v);  // backward: cancels the phase of the forward pass
  std::reverse(v.begin(), v.end());
  return v;
}

Series cfcFilter(const Series& s, double cfc) {
  Series out = s;
  out.y = cfcFilter(s.y, cfc, uniformSampleRate(s.t));
  return out;
}

Series cfcFilterAtOwnTimes(const Series& s, double cfc) {
  if (s.t.size() < 8 || !(s.t.back() > s.t.front())) return s;
  const double dt = (s.t.back() - s.t.front()) / static_cast<double>(s.t.size() - 1);
  const Series f = cfcFilter(resample(s, dt), cfc);
  Series out = s;
  for (std::size_t i = 0; i < s.t.size(); ++i) out.y[i] = interpolate(f, s.t[i], s.y[i]);
  return out;
}

double uniformSampleRate(const std::vector<double>& t, double tolerance) {
  if (t.size() < 2) throw InputError("series needs at least two samples for a sample rate");
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  if (!(dt > 0.0)) throw InputError("series time must increase");
  for (std::size_t i = 1; i < t.size(); ++i)
    if (std::abs((t[i] - t[i - 1]) - dt) > tolerance * dt + 1e-12 * std::abs(t[i]))
      throw InputError("series is not uniformly sampled (step " + std::to_string(t[i] - t[i - 1]) +
                       " s at sample " + std::to_string(i) + ", mean " + std::to_string(dt) +
                       " s); resample it first");
  return 1.0 / dt;
}

double interpolate(const Series& s, double t, double outside) {
  if (s.t.empty() || t < s.t.front() || t > s.t.back() || std::isnan(t)) return outside;
  auto it = std::upper_bound(s.t.begin(), s.t.end(), t);
  if (it == s.t.end()) return s.y.back();
  const std::size_t i = static_cast<std::size_t>(it - s.t.begin());
  if (i == 0) return s.y.front();
  const double w = (t - s.t[i - 1]) / (s.t[i] - s.t[i - 1]);
  return s.y[i - 1] + w * (s.y[i] - s.y[i - 1]);
}

Series resample(const Series& s, double dt, double t0, double t1) {
  if (s.t.empty()) throw InputError("resample: empty series '" + s.name + "'");
  if (!(dt > 0.0) || !(t1 >= t0)) throw InputError("resample: need dt > 0 and t1 >= t0");
  Series out;
  out.name = s.name;
  out.unit = s.unit;
  const std::size_t n = static_cast<std::size_t>(std::floor((t1 - t0) / dt + 1e-9)) + 1;
  out.t.resize(n);
  out.y.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = t0 + dt * static_cast<double>(i);
    out.t[i] = t;
    if (t <= s.t.front())
      out.y[i] = s.y.front();
    else if (t >= s.t.back())
      out.y[i] = s.y.back();
    else
      out.y[i] = interpolate(s, t, 0.0);
  }
  return out;
}

Series resample(const Series& s, double dt) {
  if (s.t.empty()) throw InputError("resample: empty series '" + s.name + "'");
  return resample(s, dt, s.t.front(), s.t.back());
}

std::vector<double> derivative(const std::vector<double>& y, double dt) {
  const std::size_t n = y.size();
  if (n < 3) throw InputError("derivative needs at least 3 samples");
  std::vector<double> d(n);
  for (std::size_t i = 1; i + 1 < n; ++i) d[i] = (y[i + 1] - y[i - 1]) / (2.0 * dt);
  d[0] = (-3.0 * y[0] + 4.0 * y[1] - y[2]) / (2.0 * dt);
  d[n - 1] = (3.0 * y[n - 1] - 4.0 * y[n - 2] + y[n - 3]) / (2.0 * dt);
  return d;
}

std::vector<double> derivative5(const std::vector<double>& y, double dt) {
  const std::size_t n = y.size();
  if (n < 5) throw InputError("5-point derivative needs at least 5 samples");
  std::vector<double> d = derivative(y, dt);
  for (std::size_t i = 2; i + 2 < n; ++i)
    d[i] = (8.0 * (y[i + 1] - y[i - 1]) - (y[i + 2] - y[i - 2])) / (12.0 * dt);
  return d;
}

Series derivative(const Series& s) {
  Series out = s;
  out.y = derivative(s.y, 1.0 / uniformSampleRate(s.t));
  out.unit = s.unit + "/s";
  return out;
}

double onsetTime(const Series& s, double fraction) {
  double peak = 0.0;
  for (double v : s.y) peak = std::max(peak, std::abs(v));
  if (!(peak > 0.0)) throw InputError("onset of '" + s.name + "': the series is zero throughout");
  const double level = fraction * peak;
  for (std::size_t i = 0; i < s.y.size(); ++i) {
    if (std::abs(s.y[i]) >= level) {
      if (i == 0) return s.t[0];
      const double a = std::abs(s.y[i - 1]), b = std::abs(s.y[i]);
      const double w = (b > a) ? (level - a) / (b - a) : 1.0;
      return s.t[i - 1] + w * (s.t[i] - s.t[i - 1]);
    }
  }
  return s.t.back();
}

Series shifted(const Series& s, double dt) {
  Series out = s;
  for (double& t : out.t) t += dt;
  return out;
}

std::vector<Series> alignOnsets(const std::vector<Series>& traces, double fraction) {
  std::vector<double> onset;
  for (const Series& s : traces) onset.push_back(onsetTime(s, fraction));
  const double mean = traces.empty() ? 0.0
                                     : std::accumulate(onset.begin(), onset.end(), 0.0) /
                                           static_cast<double>(onset.size());
  std::vector<Series> out;
  for (std::size_t k = 0; k < traces.size(); ++k) out.push_back(shifted(traces[k], mean - onset[k]));
  return out;
}

double integral(const Series& s) {
  double sum = 0.0;
  for (std::size_t i = 1; i < s.t.size(); ++i)
    sum += 0.5 * (s.y[i] + s.y[i - 1]) * (s.t[i] - s.t[i - 1]);
  return sum;
}

Series cumulativeIntegral(const Series& s) {
  Series out = s;
  out.unit = s.unit + "*s";
  double sum = 0.0;
  if (!out.y.empty()) out.y[0] = 0.0;
  for (std::size_t i = 1; i < s.t.size(); ++i) {
    sum += 0.5 * (s.y[i] + s.y[i - 1]) * (s.t[i] - s.t[i - 1]);
    out.y[i] = sum;
  }
  return out;
}

}  // namespace costa::analysis
