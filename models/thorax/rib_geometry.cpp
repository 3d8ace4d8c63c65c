// costa/models/thorax/rib_geometry.cpp — Holcombe 2016 rib paths and rib sections (see .h).
#include "models/thorax/rib_geometry.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>

#include "src/core/error.h"
#include "src/core/text_table.h"

namespace costa::models {

std::string thoraxDataDir() {
  if (const char* env = std::getenv("COSTA_MODELS_DIR")) return std::string(env) + "/thorax/data";
  return COSTA_THORAX_DATA_DIR;
}

std::array<RibShapeParams, 12> readHolcombeRibs(const std::string& sex, const std::string& path) {
  const std::string file =
      path.empty() ? thoraxDataDir() + "/holcombe2016_rib_inplane_shape_params.csv" : path;
  const TextTable t = readTextTable(file);
  std::array<RibShapeParams, 12> out{};
  std::array<bool, 12> seen{};
  const std::size_t cs = t.column("sex"), cr = t.column("rib");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (t.text(r, cs) != sex) continue;
    const double rib = t.number(r, cr);
    if (rib < 1 || rib > 12 || rib != std::floor(rib))
      throw InputError(file, t.lines[r], "rib", "expected an integer 1..12");
    const int i = static_cast<int>(rib) - 1;
    if (seen[i]) throw InputError(file, t.lines[r], "rib", "duplicate rib for sex " + sex);
    seen[i] = true;
    RibShapeParams& p = out[i];
    p.rib = i + 1;
    p.Sx = 1e-3 * t.number(r, "Sx_mm");
    p.PkX = t.number(r, "PkX");
    p.PkY = t.number(r, "PkY");
    p.proxInnerAngleDeg = t.number(r, "proxInnAngle_deg");
    p.Bp = t.number(r, "Bp");
    p.Bd = t.number(r, "Bd");
    if (!(p.Sx > 0) || !(p.PkX > 0 && p.PkX < 1) || !(p.PkY > 0))
      throw InputError(file, t.lines[r], "Sx_mm/PkX/PkY",
                       "expected Sx > 0 mm, 0 < PkX < 1, PkY > 0");
  }
  for (int i = 0; i < 12; ++i)
    if (!seen[i])
      throw InputError(file, 0, "rib", "no row for sex " + sex + " rib " + std::to_string(i + 1));
  return out;
}

namespace {

/// Bisection root of f on [a, b] (f(a), f(b) of opposite signs or zero).
double bisect(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int it = 0; it < 200 && b - a > 1e-14; ++it) {
    const double m = 0.5 * (a + b), fm = f(m);
    if ((fm <= 0) == (fa <= 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

struct Path2 {
  std::vector<std::array<double, 2>> pts;  // normalised by Sx
};

/// Dense normalised polyline of the three pieces (header), about 600 points.
Path2 densePath(const RibShapeParams& p) {
  const std::string who = "Holcombe rib " + std::to_string(p.rib);
  const double alpha = std::atan2(p.PkY, p.PkX);
  const double pia = p.proxInnerAngleDeg * M_PI / 180.0;
  // --- proximal spiral p(θ) = e^{Bθ}(cos θ, sin θ)
  const double B = p.Bp;
  auto px = [B](double t) { return std::exp(B * t) * std::cos(t); };
  auto py = [B](double t) { return std::exp(B * t) * std::sin(t); };
  const double phi = std::atan2(1.0, B);  // tangent angle = θ + φ
  // θ_pk: θ + φ + π ≡ −α (mod 2π), the k nearest π/2
  double thPk = -alpha - phi - M_PI;
  while (thPk < M_PI / 2 - M_PI) thPk += 2 * M_PI;
  while (thPk > M_PI / 2 + M_PI) thPk -= 2 * M_PI;
  const double cutx = px(thPk), cuty = py(thPk);
  const double thMax = 2 * std::atan(std::sqrt(B * B + 1) + B), thMin = thMax + M_PI;
  if (!(cuty > py(thMin)))
    throw InputError(who + ": proximal spiral does not reach back to the peak's height");
  const double thO = bisect([&](double t) { return py(t) - cuty; }, thMax, thMin);
  const double angT = pia - alpha;  // reversed tangent angle where the straight segment leaves
  // θ_ch: θ + φ + π ≡ angT (mod 2π), inside [θ_max, θ_o]
  double thCh = angT - phi - M_PI;
  while (thCh < thMax) thCh += 2 * M_PI;
  while (thCh - 2 * M_PI >= thMax) thCh -= 2 * M_PI;
  if (!(angT > 0))
    throw InputError(who + ": proximal inner angle must exceed the peak direction atan(PkY/PkX)");
  // Tangent point past the cut: RibModeler.m then uses the cut itself (and penalises the fit);
  // the straight segment has zero length and the path leaves along the spiral. Holcombe's male
  // rib 12 is such a case (θ_ch exceeds θ_o by 0.008 rad).
  if (thCh > thO) thCh = thO;
  const double tx = px(thCh), ty = py(thCh);
  const double xe = tx - (ty - cuty) / std::tan(angT);
  const double s = std::hypot(p.PkX, p.PkY) / (cutx - xe);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  auto prox = [&](double t) -> std::array<double, 2> {
    const double u = s * (px(t) - xe), v = s * (py(t) - cuty);
    return {ca * u - sa * v, sa * u + ca * v};
  };
  // --- distal spiral q(θ) = e^{Bd θ}(−cos θ, sin θ)
  const double Bd = p.Bd;
  auto qx = [Bd](double t) { return -std::exp(Bd * t) * std::cos(t); };
  auto qy = [Bd](double t) { return std::exp(Bd * t) * std::sin(t); };
  const double thM = 2 * std::atan(std::sqrt(Bd * Bd + 1) + Bd);
  const double mx = qx(thM), my = qy(thM);
  const double slope = -p.PkY / (1 - p.PkX);
  // g(θ) = (q_y − m_y) − slope (q_x − m_x): zero where the chord has the required slope; the
  // first zero after θ_m with q_x > m_x (the end lies on the +X side of the peak).
  auto g = [&](double t) { return (qy(t) - my) - slope * (qx(t) - mx); };
  double thE = -1;
  const double dt = 1e-3;
  for (double t = thM + 2 * dt; t < thM + 2 * M_PI; t += dt) {  // g(θ_m) = 0: start past it
    if ((g(t) <= 0) != (g(t - dt) <= 0) && qx(t) > mx) {
      thE = bisect(g, t - dt, t);
      break;
    }
  }
  if (thE < 0) throw InputError(who + ": distal spiral never reaches the distal end");
  const double sd = std::hypot(1 - p.PkX, p.PkY) / std::hypot(qx(thE) - mx, qy(thE) - my);
  auto dist = [&](double t) -> std::array<double, 2> {
    return {(qx(t) - mx) * sd + p.PkX, (qy(t) - my) * sd + p.PkY};
  };
  Path2 out;
  const std::array<double, 2> c = prox(thCh);
  const int nLine = 60, nProx = 250, nDist = 300;
  for (int i = 0; i < nLine; ++i) {
    const double f = static_cast<double>(i) / nLine;
    out.pts.push_back({f * c[0], f * c[1]});
  }
  for (int i = 0; i < nProx; ++i)
    out.pts.push_back(prox(thCh + (thPk - thCh) * static_cast<double>(i) / nProx));
  for (int i = 0; i <= nDist; ++i)
    out.pts.push_back(dist(thM + (thE - thM) * static_cast<double>(i) / nDist));
  return out;
}

}  // namespace

std::vector<std::array<double, 2>> ribCentroidalPath(const RibShapeParams& p, int points) {
  if (points < 2) throw InputError("ribCentroidalPath: need at least 2 points");
  const Path2 d = densePath(p);
  std::vector<double> cum(d.pts.size(), 0.0);
  for (std::size_t i = 1; i < d.pts.size(); ++i)
    cum[i] = cum[i - 1] + std::hypot(d.pts[i][0] - d.pts[i - 1][0], d.pts[i][1] - d.pts[i - 1][1]);
  std::vector<std::array<double, 2>> out;
  std::size_t k = 1;
  for (int i = 0; i < points; ++i) {
    const double s = cum.back() * static_cast<double>(i) / (points - 1);
    while (k + 1 < cum.size() && cum[k] < s) ++k;
    const double w = cum[k] > cum[k - 1] ? (s - cum[k - 1]) / (cum[k] - cum[k - 1]) : 0.0;
    const double wc = std::min(1.0, std::max(0.0, w));
    out.push_back({p.Sx * (d.pts[k - 1][0] + wc * (d.pts[k][0] - d.pts[k - 1][0])),
                   p.Sx * (d.pts[k - 1][1] + wc * (d.pts[k][1] - d.pts[k - 1][1]))});
  }
  out.front() = {0.0, 0.0};
  out.back() = {p.Sx, 0.0};
  return out;
}

double ribPathLength(const RibShapeParams& p) {
  const Path2 d = densePath(p);
  double L = 0;
  for (std::size_t i = 1; i < d.pts.size(); ++i)
    L += std::hypot(d.pts[i][0] - d.pts[i - 1][0], d.pts[i][1] - d.pts[i - 1][1]);
  return L * p.Sx;
}

RibSectionDims ribSectionDims(int rib) {
  // ASSUMED (see header): {a in-plane semi-axis, b superior–inferior semi-axis, cortex t} [mm].
  // Rib 1 is flat and broad in its own plane; ribs 3–9 the typical 6–7 mm × 11–12 mm shaft;
  // the lower ribs taper.
  static const double dims[12][3] = {{6.5, 2.8, 1.2}, {4.0, 4.5, 1.0}, {3.4, 5.5, 0.9},
                                     {3.3, 6.0, 0.9}, {3.3, 6.0, 0.9}, {3.3, 6.0, 0.9},
                                     {3.3, 6.0, 0.9}, {3.2, 5.8, 0.9}, {3.2, 5.5, 0.9},
                                     {3.0, 5.0, 0.85}, {2.8, 4.5, 0.8}, {2.6, 3.8, 0.8}};
  if (rib < 1 || rib > 12) throw InputError("ribSectionDims: rib must be 1..12");
  const double* d = dims[rib - 1];
  return {1e-3 * d[0], 1e-3 * d[1], 1e-3 * d[2]};
}

fe::BeamSection ribSection(int rib, bool solid, int nr, int ntheta, double cortex_m, double scale) {
  if (!(scale > 0) || !std::isfinite(scale))
    throw InputError("rib " + std::to_string(rib) + " section: scale must be > 0, got " +
                     std::to_string(scale));
  RibSectionDims d = ribSectionDims(rib);
  if (cortex_m > 0) {
    if (!(cortex_m < std::min(d.a, d.b)))
      throw InputError("rib " + std::to_string(rib) + " section: cortex " +
                       std::to_string(1e3 * cortex_m) + " mm must be thinner than the smaller "
                       "semi-axis " + std::to_string(1e3 * std::min(d.a, d.b)) + " mm");
    d.t = cortex_m;
  }
  d.a *= scale;
  d.b *= scale;
  d.t *= scale;
  const std::string name = "rib" + std::to_string(rib) + (solid ? "_solid" : "_cortical");
  if (solid) return fe::ellipticSection(d.a, d.b, 0, 0, nr, ntheta, name);
  return fe::ellipticSection(d.a, d.b, d.a - d.t, d.b - d.t, nr, ntheta, name);
}

namespace {
// Kemper et al. 2005 (Stapp 49:199) rib cortical coupon means, tension at 0.5 /s.
constexpr double kKemperE = 13.9e9, kKemperYield = 93.9e6, kKemperUltimate = 124.2e6,
                 kKemperUltimateStrain = 0.027, kKemperYieldStrain = 0.00883;
constexpr double kKemperTangent = (kKemperUltimate - kKemperYield) / (kKemperUltimateStrain - kKemperYieldStrain);
}  // namespace

double ribFailureTotalStrain(double fail) {
  const double Ep = kKemperE * kKemperTangent / (kKemperE - kKemperTangent);
  return fail + (kKemperYield + Ep * fail) / kKemperE;
}

fe::SolidMaterial ribBoneMaterial(const std::string& kind, double density, double youngs,
                                  double failureStress, double plasticFailureStrain,
                                  const std::string& fracture) {
  if (fracture != "erode" && fracture != "crack_closure")
    throw InputError("rib fracture '" + fracture + "': expected erode or crack_closure");
  if (fracture == "crack_closure" && kind == "plasticity")
    throw InputError("rib fracture 'crack_closure': implemented for the elastic_rate_failure rib "
                     "material only, not for '" + kind + "'");
  if (kind == "elastic" || (kind == "elastic_rate_failure" && !(failureStress > 0)))
    return fe::MaterialCardOf<fe::LinearElastic>{fe::LinearElastic::Params{density, youngs, 0.3}};
  if (kind == "elastic_rate_failure") {
    fe::ElasticFailure::Params p;
    p.density = density;
    p.youngs = youngs;
    p.poisson = 0.3;
    p.failure_stress = failureStress;
    p.crack_closure = fracture == "crack_closure";
    return fe::MaterialCardOf<fe::ElasticFailure>{p};
  }
  if (kind == "plasticity") {
    fe::PiecewiseLinearPlasticity::Params p;
    p.density = density;
    p.youngs = kKemperE;
    p.poisson = 0.3;
    p.yield = kKemperYield;
    p.tangent = kKemperTangent;
    p.fail_strain = plasticFailureStrain >= 0 ? plasticFailureStrain : kKemperUltimateStrain - kKemperUltimate / kKemperE;
    return fe::MaterialCardOf<fe::PiecewiseLinearPlasticity>{p};
  }
  throw InputError("rib material '" + kind +
                   "': expected elastic_rate_failure, elastic or plasticity");
}

}  // namespace costa::models
