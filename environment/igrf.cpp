#include "environment/igrf.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "environment/constants.hpp"
#include "environment/earth.hpp"
#include "environment/format.hpp"

namespace formsim::environment {

namespace detail {
// Generated at build time from environment/data/igrf14coeffs.txt (environment/CMakeLists.txt).
extern const unsigned char kIgrf14Table[];
extern const std::size_t kIgrf14Table_size;
}  // namespace detail

namespace {

constexpr int index_of(int n, int m) { return n * (n + 1) / 2 + m; }

// Schmidt factors S_{n,m} of Nguyen, §6.
struct SchmidtFactors {
  std::array<double, kIgrfCoefficientCount> s{};
  SchmidtFactors() {
    s[index_of(0, 0)] = 1.0;
    for (int n = 1; n <= kIgrfMaxDegree; ++n) {
      s[index_of(n, 0)] = s[index_of(n - 1, 0)] * (2.0 * n - 1.0) / n;
      for (int m = 1; m <= n; ++m) {
        const double delta = (m == 1) ? 1.0 : 0.0;
        s[index_of(n, m)] = s[index_of(n, m - 1)] * std::sqrt((n - m + 1) * (delta + 1.0) / (n + m));
      }
    }
  }
};

// K^{n,m} of the Gauss-normalised recursion.
double k_factor(int n, int m) {
  if (n < 2) {
    return 0.0;
  }
  return ((n - 1.0) * (n - 1.0) - m * m) / ((2.0 * n - 1.0) * (2.0 * n - 3.0));
}

std::vector<std::string> split_ws(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  std::string token;
  while (in >> token) {
    out.push_back(token);
  }
  return out;
}

double parse_number(const std::string& token, std::string_view source, int line_no) {
  char* end = nullptr;
  const double v = std::strtod(token.c_str(), &end);
  if (end == token.c_str() || *end != '\0' || !std::isfinite(v)) {
    throw std::invalid_argument(std::string(source) + " line " + std::to_string(line_no) +
                                ": '" + token + "' is not a number");
  }
  return v;
}

// The potential field holds down to its sources: refuse only the core and non-finite input.
void check_radius(double radius_m, double longitude_rad) {
  if (!std::isfinite(radius_m) || !std::isfinite(longitude_rad)) {
    throw std::out_of_range("position is not finite");
  }
  if (!(radius_m >= kCoreRadiusM)) {
    throw std::out_of_range("radius " + detail::format_number(radius_m / 1000.0) + " km is below the core-mantle boundary (" +
                            detail::format_number(kCoreRadiusM / 1000.0) +
                            " km); IGRF models the field of sources inside it");
  }
}

}  // namespace

bool below_ellipsoid(double geocentric_latitude_rad, double radius_m) {
  constexpr double kRoundOffM = 1e-3;
  return radius_m < ellipsoid_radius_m(geocentric_latitude_rad, kWgs84) - kRoundOffM;
}

// ---------------------------------------------------------------- MagneticField

double MagneticField::horizontal_nT() const { return std::hypot(north_nT, east_nT); }
double MagneticField::total_nT() const { return std::sqrt(north_nT * north_nT + east_nT * east_nT + down_nT * down_nT); }
double MagneticField::declination_rad() const { return std::atan2(east_nT, north_nT); }
double MagneticField::inclination_rad() const { return std::atan2(down_nT, horizontal_nT()); }

// ---------------------------------------------------------------- IgrfField

double IgrfField::g_nT(int n, int m) const {
  if (n < 1 || n > kIgrfMaxDegree || m < 0 || m > n) {
    throw std::out_of_range("IGRF coefficient (n, m) = (" + std::to_string(n) + ", " + std::to_string(m) +
                            ") outside 1 ≤ n ≤ 13, 0 ≤ m ≤ n");
  }
  return g_[index_of(n, m)];
}

double IgrfField::h_nT(int n, int m) const {
  g_nT(n, m);  // range check
  return h_[index_of(n, m)];
}

SphericalField IgrfField::synthesize(double radius_m, double colatitude_rad, double longitude_rad) const {
  if (!(radius_m > 0.0)) {
    throw std::out_of_range("radius_m must be positive");
  }
  const double ct = std::cos(colatitude_rad);
  const double st = std::sin(colatitude_rad);
  const double cp = std::cos(longitude_rad);
  const double sp = std::sin(longitude_rad);

  // P^{n,m}, ∂P^{n,m}/∂θ and Q^{n,m} = P^{n,m}/sin θ (m ≥ 1) by the same recursion, so that B_φ
  // stays finite at the poles without dividing by sin θ.
  std::array<double, kIgrfCoefficientCount> p{};
  std::array<double, kIgrfCoefficientCount> dp{};
  std::array<double, kIgrfCoefficientCount> q{};
  p[0] = 1.0;
  dp[0] = 0.0;
  std::array<double, kIgrfMaxDegree + 1> cos_m{};
  std::array<double, kIgrfMaxDegree + 1> sin_m{};
  cos_m[0] = 1.0;
  sin_m[0] = 0.0;
  for (int m = 1; m <= kIgrfMaxDegree; ++m) {
    cos_m[m] = cos_m[m - 1] * cp - sin_m[m - 1] * sp;
    sin_m[m] = sin_m[m - 1] * cp + cos_m[m - 1] * sp;
  }

  const double ar = kIgrfReferenceRadiusM / radius_m;
  double ar_pow = ar * ar;  // (a/r)^(n+2), n = 0
  double b_r = 0.0;
  double b_theta = 0.0;
  double b_phi = 0.0;
  for (int n = 1; n <= kIgrfMaxDegree; ++n) {
    ar_pow *= ar;
    double sum_r = 0.0;
    double sum_t = 0.0;
    double sum_p = 0.0;
    for (int m = 0; m <= n; ++m) {
      const int k = index_of(n, m);
      if (m == n) {
        const int km = index_of(n - 1, n - 1);
        p[k] = st * p[km];
        dp[k] = st * dp[km] + ct * p[km];
        q[k] = p[km];
      } else {
        const int k1 = index_of(n - 1, m);
        const double kk = k_factor(n, m);
        const bool has_n2 = (n - 2) >= m;  // P^{n−2,m} exists (else it is 0)
        const double p2 = has_n2 ? p[index_of(n - 2, m)] : 0.0;
        const double dp2 = has_n2 ? dp[index_of(n - 2, m)] : 0.0;
        const double q2 = has_n2 ? q[index_of(n - 2, m)] : 0.0;
        p[k] = ct * p[k1] - kk * p2;
        dp[k] = ct * dp[k1] - st * p[k1] - kk * dp2;
        q[k] = ct * q[k1] - kk * q2;
      }
      const double gc = gs_[k] * cos_m[m] + hs_[k] * sin_m[m];
      sum_r += gc * p[k];
      sum_t += gc * dp[k];
      if (m > 0) {
        sum_p += m * (gs_[k] * sin_m[m] - hs_[k] * cos_m[m]) * q[k];
      }
    }
    b_r += ar_pow * (n + 1) * sum_r;
    b_theta -= ar_pow * sum_t;
    b_phi += ar_pow * sum_p;
  }
  return SphericalField{b_r, b_theta, b_phi};
}

double IgrfField::potential_nT_m(double radius_m, double colatitude_rad, double longitude_rad) const {
  if (!(radius_m > 0.0)) {
    throw std::out_of_range("radius_m must be positive");
  }
  const double ct = std::cos(colatitude_rad);
  const double st = std::sin(colatitude_rad);
  std::array<double, kIgrfCoefficientCount> p{};
  p[0] = 1.0;
  const double ar = kIgrfReferenceRadiusM / radius_m;
  double ar_pow = ar;  // (a/r)^(n+1), n = 0
  double v = 0.0;
  for (int n = 1; n <= kIgrfMaxDegree; ++n) {
    ar_pow *= ar;
    double sum = 0.0;
    for (int m = 0; m <= n; ++m) {
      const int k = index_of(n, m);
      if (m == n) {
        p[k] = st * p[index_of(n - 1, n - 1)];
      } else {
        const double p2 = (n - 2) >= m ? p[index_of(n - 2, m)] : 0.0;
        p[k] = ct * p[index_of(n - 1, m)] - k_factor(n, m) * p2;
      }
      sum += (gs_[k] * std::cos(m * longitude_rad) + hs_[k] * std::sin(m * longitude_rad)) * p[k];
    }
    v += ar_pow * sum;
  }
  return kIgrfReferenceRadiusM * v;
}

MagneticField IgrfField::geocentric(double latitude_rad, double longitude_rad, double radius_m) const {
  if (!(std::fabs(latitude_rad) <= kHalfPi)) {
    throw std::out_of_range("latitude " + detail::format_number(latitude_rad * kRadToDeg) + "° outside [−90°, 90°]");
  }
  check_radius(radius_m, longitude_rad);
  const SphericalField s = synthesize(radius_m, kHalfPi - latitude_rad, longitude_rad);
  return MagneticField{-s.b_theta_nT, s.b_phi_nT, -s.b_r_nT};
}

MagneticField IgrfField::geodetic(double latitude_rad, double longitude_rad, double height_m) const {
  if (!(std::fabs(latitude_rad) <= kHalfPi)) {
    throw std::out_of_range("latitude " + detail::format_number(latitude_rad * kRadToDeg) + "° outside [−90°, 90°]");
  }
  if (!std::isfinite(height_m)) {
    throw std::out_of_range("height is not finite");
  }
  const Eigen::Vector3d r = site_position_ecef_m(Geodetic{latitude_rad, longitude_rad, height_m}, kWgs84);
  const double rho = std::hypot(r.x(), r.y());
  const double radius = r.norm();
  check_radius(radius, longitude_rad);
  const double lat_c = std::atan2(r.z(), rho);
  const SphericalField s = synthesize(radius, kHalfPi - lat_c, longitude_rad);
  // Rotate the spherical NED about East by ψ = φ_gd − φ_gc into the geodetic NED.
  const double psi = latitude_rad - lat_c;
  const double n_c = -s.b_theta_nT;
  const double d_c = -s.b_r_nT;
  return MagneticField{n_c * std::cos(psi) + d_c * std::sin(psi), s.b_phi_nT,
                       -n_c * std::sin(psi) + d_c * std::cos(psi)};
}

Eigen::Vector3d IgrfField::field_ecef_nT(const Eigen::Vector3d& r_ecef_m) const {
  const double rho = std::hypot(r_ecef_m.x(), r_ecef_m.y());
  const double radius = r_ecef_m.norm();
  check_radius(radius, 0.0);
  const double colat = std::atan2(rho, r_ecef_m.z());
  const double lon = std::atan2(r_ecef_m.y(), r_ecef_m.x());
  const SphericalField s = synthesize(radius, colat, lon);
  const double ct = std::cos(colat);
  const double st = std::sin(colat);
  const double cp = std::cos(lon);
  const double sp = std::sin(lon);
  const Eigen::Vector3d r_hat(st * cp, st * sp, ct);
  const Eigen::Vector3d theta_hat(ct * cp, ct * sp, -st);
  const Eigen::Vector3d phi_hat(-sp, cp, 0.0);
  return s.b_r_nT * r_hat + s.b_theta_nT * theta_hat + s.b_phi_nT * phi_hat;
}

Eigen::Vector3d IgrfField::field_eci_nT(const Eigen::Vector3d& r_eci_m, const Eigen::Matrix3d& ecef_from_eci) const {
  return ecef_from_eci.transpose() * field_ecef_nT(ecef_from_eci * r_eci_m);
}

// ---------------------------------------------------------------- IgrfModel

IgrfModel IgrfModel::igrf14() { return from_text(igrf14_table_text(), "embedded igrf14coeffs.txt"); }

IgrfModel IgrfModel::from_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error("cannot open IGRF coefficient file '" + path + "'");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return from_text(text.str(), path);
}

IgrfModel IgrfModel::from_text(std::string_view text, std::string_view source) {
  const auto fail = [&](int line_no, const std::string& why) {
    return std::invalid_argument(std::string(source) + " line " + std::to_string(line_no) + ": " + why);
  };
  IgrfModel model;
  model.schmidt_ = SchmidtFactors().s;
  std::array<std::vector<bool>, 2> seen;  // g, h per coefficient index
  std::istringstream in{std::string(text)};
  std::string line;
  int line_no = 0;
  bool have_epochs = false;
  std::size_t n_epochs = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') {
      line.pop_back();
    }
    const std::vector<std::string> tok = split_ws(line);
    if (tok.empty() || tok[0][0] == '#' || tok[0] == "c/s") {
      continue;
    }
    if (tok[0] == "g/h") {
      if (tok.size() < 6) {
        throw fail(line_no, "the g/h header needs at least two model epochs and the SV column");
      }
      for (std::size_t k = 3; k + 1 < tok.size(); ++k) {
        model.epochs_.push_back(parse_number(tok[k], source, line_no));
        if (model.epochs_.size() > 1 && !(model.epochs_.back() > model.epochs_[model.epochs_.size() - 2])) {
          throw fail(line_no, "model epochs must increase");
        }
      }
      n_epochs = model.epochs_.size();
      model.g_.assign(n_epochs, {});
      model.h_.assign(n_epochs, {});
      seen[0].assign(kIgrfCoefficientCount, false);
      seen[1].assign(kIgrfCoefficientCount, false);
      have_epochs = true;
      continue;
    }
    if (tok[0] != "g" && tok[0] != "h") {
      throw fail(line_no, "expected a line starting with g or h, found '" + tok[0] + "'");
    }
    if (!have_epochs) {
      throw fail(line_no, "coefficient line before the 'g/h n m <epochs>' header");
    }
    if (tok.size() != 3 + n_epochs + 1) {
      throw fail(line_no, "expected " + std::to_string(3 + n_epochs + 1) + " columns, found " +
                              std::to_string(tok.size()));
    }
    const int n = static_cast<int>(parse_number(tok[1], source, line_no));
    const int m = static_cast<int>(parse_number(tok[2], source, line_no));
    if (n < 1 || n > kIgrfMaxDegree || m < 0 || m > n || (tok[0] == "h" && m == 0)) {
      throw fail(line_no, "invalid degree/order (" + tok[1] + ", " + tok[2] + ") for " + tok[0]);
    }
    const int which = tok[0] == "g" ? 0 : 1;
    const int k = index_of(n, m);
    if (seen[which][k]) {
      throw fail(line_no, "duplicate coefficient " + tok[0] + " " + tok[1] + " " + tok[2]);
    }
    seen[which][k] = true;
    auto& series = which == 0 ? model.g_ : model.h_;
    for (std::size_t e = 0; e < n_epochs; ++e) {
      series[e][k] = parse_number(tok[3 + e], source, line_no);
    }
    (which == 0 ? model.g_sv_ : model.h_sv_)[k] = parse_number(tok.back(), source, line_no);
  }
  if (!have_epochs) {
    throw std::invalid_argument(std::string(source) + ": no 'g/h n m <epochs>' header found");
  }
  for (int n = 1; n <= kIgrfMaxDegree; ++n) {
    for (int m = 0; m <= n; ++m) {
      const int k = index_of(n, m);
      if (!seen[0][k] || (m > 0 && !seen[1][k])) {
        throw std::invalid_argument(std::string(source) + ": coefficient " + (seen[0][k] ? "h " : "g ") +
                                    std::to_string(n) + " " + std::to_string(m) + " is missing");
      }
    }
  }
  return model;
}

IgrfField IgrfModel::at(double year) const {
  if (!(year >= first_epoch() && year <= last_valid_epoch())) {
    throw std::out_of_range("decimal year " + detail::format_number(year) + " outside the IGRF validity [" +
                            detail::format_number(first_epoch()) + ", " +
                            detail::format_number(last_valid_epoch()) + "]");
  }
  IgrfField field;
  field.decimal_year_ = year;
  const std::size_t last = epochs_.size() - 1;
  if (year >= epochs_[last]) {
    const double dt = year - epochs_[last];
    for (int k = 0; k < kIgrfCoefficientCount; ++k) {
      field.g_[k] = g_[last][k] + g_sv_[k] * dt;
      field.h_[k] = h_[last][k] + h_sv_[k] * dt;
    }
  } else {
    std::size_t i = 0;
    while (i + 1 < last && year >= epochs_[i + 1]) {
      ++i;
    }
    const double w = (year - epochs_[i]) / (epochs_[i + 1] - epochs_[i]);
    for (int k = 0; k < kIgrfCoefficientCount; ++k) {
      field.g_[k] = (1.0 - w) * g_[i][k] + w * g_[i + 1][k];
      field.h_[k] = (1.0 - w) * h_[i][k] + w * h_[i + 1][k];
    }
  }
  for (int k = 0; k < kIgrfCoefficientCount; ++k) {
    field.gs_[k] = schmidt_[k] * field.g_[k];
    field.hs_[k] = schmidt_[k] * field.h_[k];
  }
  return field;
}

std::string_view igrf14_table_text() {
  return std::string_view(reinterpret_cast<const char*>(detail::kIgrf14Table), detail::kIgrf14Table_size);
}

}  // namespace formsim::environment
