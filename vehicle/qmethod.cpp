#include "vehicle/qmethod.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

namespace formsim::vehicle {

double wahba_weight(double sigma_rad, WahbaWeighting weighting) {
  if (!(sigma_rad > 0.0) || !std::isfinite(sigma_rad)) {
    throw std::invalid_argument("wahba_weight: sigma_rad must be finite and > 0, got " + std::to_string(sigma_rad));
  }
  return weighting == WahbaWeighting::kInverseSigma ? 1.0 / sigma_rad : 1.0 / (sigma_rad * sigma_rad);
}

Mat4 davenport_matrix(const VectorObservation* observations, std::size_t count) {
  Mat3 b = Mat3::Zero();
  Vec3 z = Vec3::Zero();
  for (std::size_t i = 0; i < count; ++i) {
    const Vec3 bi = observations[i].b_body.normalized();
    const Vec3 ri = observations[i].r_ref.normalized();
    const double a = observations[i].weight;
    b += a * bi * ri.transpose();
    z += a * bi.cross(ri);
  }
  const double tr = b.trace();
  Mat4 k;
  k.topLeftCorner<3, 3>() = b + b.transpose() - tr * Mat3::Identity();
  k.topRightCorner<3, 1>() = z;
  k.bottomLeftCorner<1, 3>() = z.transpose();
  k(3, 3) = tr;
  return k;
}

QMethodResult q_method(const Mat4& k, double weight_sum) {
  QMethodResult result;
  Eigen::SelfAdjointEigenSolver<Mat4> solver(k);
  if (solver.info() != Eigen::Success) return result;
  // Eigenvalues come sorted ascending: the last column is the optimal quaternion (eq. 23).
  Vec4 q = solver.eigenvectors().col(3);
  if (q[3] < 0.0) q = -q;
  result.q_body_ref = Quaternion(q / q.norm());
  result.lambda_max = solver.eigenvalues()[3];
  result.eigen_gap = solver.eigenvalues()[3] - solver.eigenvalues()[2];
  result.valid = result.q_body_ref.is_finite() && result.eigen_gap > 1e-9 * weight_sum;
  return result;
}

QMethodResult q_method(const VectorObservation* observations, std::size_t count) {
  double weight_sum = 0.0;
  for (std::size_t i = 0; i < count; ++i) weight_sum += observations[i].weight;
  return q_method(davenport_matrix(observations, count), weight_sum);
}

QMethodObserver::QMethodObserver(const QMethodObserverParameters& parameters) : parameters_(parameters) {
  if (!(parameters.sign_threshold > 0.0 && parameters.sign_threshold < 2.0)) {
    throw std::invalid_argument("QMethodObserverParameters.sign_threshold must lie in (0, 2), got " +
                                std::to_string(parameters.sign_threshold));
  }
}

QMethodResult QMethodObserver::update(const VectorObservation* observations, std::size_t count) {
  QMethodResult result = q_method(observations, count);
  if (!result.valid) return result;
  if (has_estimate_ && (result.q_body_ref.coeffs() - previous_.coeffs()).norm() > parameters_.sign_threshold) {
    result.q_body_ref = result.q_body_ref.negated();  // Santos, §IV sign supervision
    ++sign_flips_;
  }
  previous_ = result.q_body_ref;
  has_estimate_ = true;
  return result;
}

namespace {
double reading_sigma(const VectorReading& r) {
  return std::sqrt(0.5 * (r.sigma_azimuth_rad * r.sigma_azimuth_rad + r.sigma_elevation_rad * r.sigma_elevation_rad));
}

// The valid Sun and Earth readings as Wahba observations into obs[0..]; their count.
std::size_t add_sun_and_earth(const VectorReading& sun, const Vec3& sun_ref, const VectorReading& earth,
                              const Vec3& earth_ref, WahbaWeighting weighting, VectorObservation* obs) {
  std::size_t n = 0;
  for (const auto* pair : {&sun, &earth}) {
    const VectorReading& r = *pair;
    const double sigma = reading_sigma(r);
    if (!r.valid || !(sigma > 0.0)) continue;
    obs[n].b_body = body_direction(r);
    obs[n].r_ref = (pair == &sun) ? sun_ref : earth_ref;
    obs[n].weight = wahba_weight(sigma, weighting);
    ++n;
  }
  return n;
}
}  // namespace

QMethodResult QMethodObserver::update(const VectorReading& sun, const Vec3& sun_ref, const VectorReading& earth,
                                      const Vec3& earth_ref) {
  VectorObservation obs[2];
  std::size_t n = add_sun_and_earth(sun, sun_ref, earth, earth_ref, parameters_.weighting, obs);
  if (n < 2) return QMethodResult{};  // one vector cannot fix three axes
  return update(obs, n);
}

QMethodResult QMethodObserver::update(const VectorReading& sun, const Vec3& sun_ref, const VectorReading& earth,
                                      const Vec3& earth_ref, const MagnetometerReading& magnetometer,
                                      const Vec3& field_ref) {
  VectorObservation obs[3];
  std::size_t n = add_sun_and_earth(sun, sun_ref, earth, earth_ref, parameters_.weighting, obs);
  const double b = magnetometer.b_body_t.norm();
  if (magnetometer.valid && magnetometer.sigma_t > 0.0 && b > 0.0 && field_ref.allFinite()) {
    obs[n].b_body = magnetometer.b_body_t;
    obs[n].r_ref = field_ref;
    obs[n].weight = wahba_weight(magnetometer.sigma_t / b, parameters_.weighting);
    ++n;
  }
  if (n < 2) return QMethodResult{};
  return update(obs, n);
}

}  // namespace formsim::vehicle
