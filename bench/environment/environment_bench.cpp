// ns per call of the environment models: those a vehicle calls every tick (the scenario's Sun
// model, the eclipse test of its Sun sensor, gravity inside the RK4 step) and the rest of the
// toolbox (time scales, Moon, IGRF, frames). Inputs change every iteration so nothing is folded away.
#include <benchmark/benchmark.h>

#include "environment/earth.hpp"
#include "environment/eclipse.hpp"
#include "environment/igrf.hpp"
#include "environment/moon.hpp"
#include "environment/orbit.hpp"
#include "environment/sun.hpp"
#include "environment/time.hpp"

namespace env = formsim::environment;

namespace {

void BM_TimeScalesFromUtc(benchmark::State& state) {
  env::CalendarDateTime utc{2022, 3, 24, 12, 2, 0.0};
  for (auto _ : state) {
    utc.second = std::fmod(utc.second + 0.37, 59.0);
    benchmark::DoNotOptimize(env::time_scales_from_utc(utc, 0.1));
  }
}
BENCHMARK(BM_TimeScalesFromUtc);

void BM_JulianDateFromCalendar(benchmark::State& state) {
  env::CalendarDateTime utc{2022, 3, 24, 12, 2, 0.0};
  for (auto _ : state) {
    utc.second = std::fmod(utc.second + 0.37, 59.0);
    benchmark::DoNotOptimize(env::julian_date(utc));
  }
}
BENCHMARK(BM_JulianDateFromCalendar);

void BM_AdvanceTimeScales(benchmark::State& state) {
  const env::TimeScales t0 = env::time_scales_from_utc(env::CalendarDateTime{2022, 3, 24, 12, 2, 0.0});
  double s = 0.0;
  for (auto _ : state) {
    s += 0.1;
    benchmark::DoNotOptimize(env::advance(t0, s));
  }
}
BENCHMARK(BM_AdvanceTimeScales);

void BM_SunAlmanacUnitMod(benchmark::State& state) {
  env::JulianDate jd{2459662.5, 0.25};
  for (auto _ : state) {
    jd.jd2 += 1e-4;
    benchmark::DoNotOptimize(env::sun_unit_almanac_mod(jd));
  }
}
BENCHMARK(BM_SunAlmanacUnitMod);

void BM_SunAlmanacFull(benchmark::State& state) {
  env::JulianDate jd{2459662.5, 0.25};
  for (auto _ : state) {
    jd.jd2 += 1e-4;
    benchmark::DoNotOptimize(env::sun_almanac(jd));
  }
}
BENCHMARK(BM_SunAlmanacFull);

void BM_SunPreciseApparent(benchmark::State& state) {
  env::JulianDate jd{2459662.5, 0.25};
  for (auto _ : state) {
    jd.jd2 += 1e-4;
    benchmark::DoNotOptimize(env::sun_precise_gcrs(jd));
  }
}
BENCHMARK(BM_SunPreciseApparent);

void BM_MoonAlmanac(benchmark::State& state) {
  env::JulianDate jd{2459662.5, 0.25};
  for (auto _ : state) {
    jd.jd2 += 1e-4;
    benchmark::DoNotOptimize(env::moon_almanac(jd));
  }
}
BENCHMARK(BM_MoonAlmanac);

void BM_MoonPrecise(benchmark::State& state) {
  env::JulianDate jd{2459662.5, 0.25};
  for (auto _ : state) {
    jd.jd2 += 1e-4;
    benchmark::DoNotOptimize(env::moon_precise_gcrs_m(jd));
  }
}
BENCHMARK(BM_MoonPrecise);

void BM_IgrfDegree13Geodetic(benchmark::State& state) {
  const env::IgrfField field = env::IgrfModel::igrf14().at(2025.3);
  double lat = 0.1;
  for (auto _ : state) {
    lat = std::fmod(lat + 0.001, 1.5);
    benchmark::DoNotOptimize(field.geodetic(lat, -1.3, 400e3));
  }
}
BENCHMARK(BM_IgrfDegree13Geodetic);

void BM_IgrfDegree13Eci(benchmark::State& state) {
  const env::IgrfField field = env::IgrfModel::igrf14().at(2025.3);
  const Eigen::Matrix3d ecef_from_eci = env::ecef_from_eci_simple(1.1);
  Eigen::Vector3d r(6778e3, 0.0, 1000e3);
  for (auto _ : state) {
    r.y() = std::fmod(r.y() + 1000.0, 3.0e6);
    benchmark::DoNotOptimize(field.field_eci_nT(r, ecef_from_eci));
  }
}
BENCHMARK(BM_IgrfDegree13Eci);

void BM_IgrfCoefficientsAtEpoch(benchmark::State& state) {
  const env::IgrfModel model = env::IgrfModel::igrf14();
  double year = 2000.0;
  for (auto _ : state) {
    year = year >= 2029.0 ? 2000.0 : year + 0.01;
    benchmark::DoNotOptimize(model.at(year));
  }
}
BENCHMARK(BM_IgrfCoefficientsAtEpoch);

void BM_SiteVector(benchmark::State& state) {
  env::Geodetic site{0.76, -1.38, 76.0};
  for (auto _ : state) {
    site.latitude_rad = std::fmod(site.latitude_rad + 1e-4, 1.5);
    benchmark::DoNotOptimize(env::site_position_ecef_m(site));
  }
}
BENCHMARK(BM_SiteVector);

void BM_KeplerStep(benchmark::State& state) {
  env::OrbitState s = env::seed001_initial_state();
  for (auto _ : state) {
    s = env::propagate_kepler(s, 10.0);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_KeplerStep);

void BM_Rk4StepJ2(benchmark::State& state) {
  env::OrbitState s = env::seed001_initial_state();
  const env::GravityModel gravity{env::kEarthGmM3_S2, true};
  for (auto _ : state) {
    s = env::rk4_step(s, 10.0, gravity);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_Rk4StepJ2);

void BM_EclipseCylindricalSeed001(benchmark::State& state) {  // the scenarios' default eclipse test
  const Eigen::Vector3d sun(1.496e11, 0.0, 0.0);
  Eigen::Vector3d r(-6778e3, 6.3e6, 0.0);
  for (auto _ : state) {
    r.y() = r.y() > 6.5e6 ? 6.3e6 : r.y() + 100.0;
    benchmark::DoNotOptimize(env::occulted_seed001(r, sun));
  }
}
BENCHMARK(BM_EclipseCylindricalSeed001);

void BM_EclipseConical(benchmark::State& state) {
  const Eigen::Vector3d sun(1.496e11, 0.0, 0.0);
  Eigen::Vector3d r(-6778e3, 6.3e6, 0.0);
  for (auto _ : state) {
    r.y() = r.y() > 6.5e6 ? 6.3e6 : r.y() + 100.0;
    benchmark::DoNotOptimize(env::illumination_conical(r, sun));
  }
}
BENCHMARK(BM_EclipseConical);

void BM_GcrsToItrsRigorous(benchmark::State& state) {
  env::JulianDate tt{2459662.5, 0.25};
  for (auto _ : state) {
    tt.jd2 += 1e-6;
    benchmark::DoNotOptimize(env::itrs_from_gcrs(tt, tt));
  }
}
BENCHMARK(BM_GcrsToItrsRigorous);

}  // namespace
