#pragma once
// IGRF-14, the International Geomagnetic Reference Field (IAGA V-MOD, 2024): degree 13, 1900–2030.
// Nguyen, §6 with the docs/REFERENCES.md erratum for B_φ.
//
//   V = a Σₙ (a/r)ⁿ⁺¹ Σₘ (gₙᵐ cos mφ + hₙᵐ sin mφ) Pₙᵐ(cos θ),  B = −∇V,  a = 6371.2 km,
//   Pₙᵐ Schmidt semi-normalised = S_{n,m} P^{n,m} with the Gauss-normalised recursion
//     P^{n,n} = sin θ P^{n−1,n−1},  P^{n,m} = cos θ P^{n−1,m} − K^{n,m} P^{n−2,m},
//     K^{n,m} = ((n−1)² − m²)/((2n−1)(2n−3)),  S_{n,0} = S_{n−1,0}(2n−1)/n,
//     S_{n,m} = S_{n,m−1} √((n−m+1)(δ¹ₘ+1)/(n+m)),
//   B_r = Σ (a/r)ⁿ⁺² (n+1) Σ (g cos mφ + h sin mφ) P
//   B_θ = −Σ (a/r)ⁿ⁺² Σ (g cos mφ + h sin mφ) ∂P/∂θ
//   B_φ = (1/sin θ) Σ (a/r)ⁿ⁺² Σ m (g sin mφ − h cos mφ) P     (seed: no m, wrong sign, ∂P in text)
// (The seed also prints (a/r)ⁿ⁻¹ in V, m up to k, and calls r, θ, φ geodetic: they are geocentric.)
// North = −B_θ, East = B_φ, Down = −B_r. Time: the 5-year models are interpolated linearly; after
// the last model (2025.0) its secular variation is applied, up to 2030.0. Outside [1900, 2030]
// the functions throw std::out_of_range (no extrapolation). The field is a potential field valid
// down to the core: points below the WGS-84 surface (the reference sphere 6371.2 km itself lies
// below it at low latitudes) are evaluated; only radii below kCoreRadiusM (≈ 3 485 km) or
// non-finite inputs are refused. `below_ellipsoid` lets a caller flag such points.
//
// Typical use: `IgrfModel model = IgrfModel::igrf14();` once, then `model.at(year)` per date (cheap)
// and evaluate the returned IgrfField (const, thread-safe, no allocation).

#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "environment/time.hpp"

namespace formsim::environment {

inline constexpr int kIgrfMaxDegree = 13;
inline constexpr int kIgrfCoefficientCount = (kIgrfMaxDegree + 1) * (kIgrfMaxDegree + 2) / 2;  // n, m ≤ 13

// Field at a point, in a local North-East-Down frame (geodetic or spherical, as the function says).
struct MagneticField {
  double north_nT = 0.0;
  double east_nT = 0.0;
  double down_nT = 0.0;
  double horizontal_nT() const;
  double total_nT() const;
  double declination_rad() const;  // D = atan2(E, N), east of true north positive
  double inclination_rad() const;  // I = atan2(Z, H), positive downward
};

// Spherical components (what the synthesis gives), nT.
// True when the geocentric radius lies below the WGS-84 surface at that geocentric latitude
// (1 mm tolerance for round-off): such a point is evaluated but worth flagging to a user.
bool below_ellipsoid(double geocentric_latitude_rad, double radius_m);

struct SphericalField {
  double b_r_nT = 0.0;
  double b_theta_nT = 0.0;
  double b_phi_nT = 0.0;
};

// The model at one epoch: Schmidt-scaled coefficients ready to evaluate.
class IgrfField {
 public:
  double decimal_year() const { return decimal_year_; }

  // Geodetic (WGS-84) latitude, east longitude, height above the ellipsoid (negative below it);
  // NED in the local geodetic frame. Throws out_of_range for |latitude| > π/2, a non-finite input
  // or a point inside the core (radius < kCoreRadiusM).
  MagneticField geodetic(double latitude_rad, double longitude_rad, double height_m) const;
  // Geocentric latitude, longitude and radius; NED in the local spherical frame. Throws
  // out_of_range as geodetic() does (radius < kCoreRadiusM, non-finite, |latitude| > π/2).
  MagneticField geocentric(double latitude_rad, double longitude_rad, double radius_m) const;
  // Field vector in ECEF (ITRS) at an ECEF position; in ECI at an ECI position given the rotation
  // ecef_from_eci at that instant (e.g. itrs_from_gcrs or ecef_from_eci_simple).
  Eigen::Vector3d field_ecef_nT(const Eigen::Vector3d& r_ecef_m) const;
  Eigen::Vector3d field_eci_nT(const Eigen::Vector3d& r_eci_m, const Eigen::Matrix3d& ecef_from_eci) const;

  // The bare spherical-harmonic synthesis (radius r > 0, colatitude θ, east longitude): no
  // surface check. For validation at the reference values IAGA/BGS publish below the surface.
  SphericalField synthesize(double radius_m, double colatitude_rad, double longitude_rad) const;
  // The scalar potential V (nT·m), for checking B = −∇V.
  double potential_nT_m(double radius_m, double colatitude_rad, double longitude_rad) const;

  // Gauss coefficients (Schmidt semi-normalised, nT) at this epoch; index n(n+1)/2 + m.
  double g_nT(int n, int m) const;
  double h_nT(int n, int m) const;

 private:
  friend class IgrfModel;
  double decimal_year_ = 0.0;
  std::array<double, kIgrfCoefficientCount> g_{};  // Schmidt semi-normalised gₙᵐ
  std::array<double, kIgrfCoefficientCount> h_{};
  std::array<double, kIgrfCoefficientCount> gs_{};  // S_{n,m} gₙᵐ (seed's g^{n,m})
  std::array<double, kIgrfCoefficientCount> hs_{};
};

// The time series of models parsed from an IAGA coefficient table (igrf14coeffs.txt layout).
class IgrfModel {
 public:
  // The table embedded in the library (environment/data/igrf14coeffs.txt).
  static IgrfModel igrf14();
  // A table in the same format read from `path` (throws std::runtime_error if unreadable).
  static IgrfModel from_file(const std::string& path);
  // Parse a table; `source` names it in error messages. Throws std::invalid_argument.
  static IgrfModel from_text(std::string_view text, std::string_view source);

  double first_epoch() const { return epochs_.front(); }
  double last_model_epoch() const { return epochs_.back(); }   // 2025.0 for IGRF-14
  double last_valid_epoch() const { return epochs_.back() + 5.0; }  // SV horizon, 2030.0
  const std::vector<double>& epochs() const { return epochs_; }

  // Coefficients at a decimal year; throws out_of_range outside [first_epoch, last_valid_epoch].
  IgrfField at(double decimal_year) const;
  IgrfField at(const CalendarDateTime& utc) const { return at(environment::decimal_year(utc)); }

 private:
  std::vector<double> epochs_;
  std::vector<std::array<double, kIgrfCoefficientCount>> g_;  // per epoch
  std::vector<std::array<double, kIgrfCoefficientCount>> h_;
  std::array<double, kIgrfCoefficientCount> g_sv_{};  // nT/yr after the last epoch
  std::array<double, kIgrfCoefficientCount> h_sv_{};
  std::array<double, kIgrfCoefficientCount> schmidt_{};  // S_{n,m}
};

// The embedded IGRF-14 table text.
std::string_view igrf14_table_text();

}  // namespace formsim::environment
