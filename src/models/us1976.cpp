// The U.S. Standard Atmosphere 1976 (us1976.hpp): the lower layers' bases, the upper table's
// hydrostatic integration, and the air's state at a geometric altitude.

#include "apogee/models/us1976.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <boost/math/quadrature/gauss.hpp>

#include "apogee/core/error.hpp"

namespace apogee {
namespace {

using namespace us1976;

// Table 4 of the standard: base geopotential altitude (m'), molecular-scale temperature gradient
// (K/m') of the seven layers up to 84.852 km' (86 km geometric); base T_M of layer 0 is 288.15 K.
constexpr std::array<double, 8> kBaseH = {0.0,     11000.0, 20000.0, 32000.0,
                                          47000.0, 51000.0, 71000.0, 84852.0};
constexpr std::array<double, 7> kLapse = {-0.0065, 0.0, 0.001, 0.0028, 0.0, -0.0028, -0.002};
constexpr double kP0 = 101325.0;
constexpr double kT0 = 288.15;
constexpr double kGMR = kG0 * kMolarMass / kGasConstant;  // g_0 M_0 / R*, K/m'

struct Bases {
  std::array<double, 7> T{}, p{};
};

// Base temperatures and pressures chained from sea level (Eqs. 23, 33a, 33b).
Bases make_bases() {
  Bases b;
  b.T[0] = kT0;
  b.p[0] = kP0;
  for (std::size_t i = 0; i + 1 < b.T.size(); ++i) {
    const double dH = kBaseH[i + 1] - kBaseH[i];
    b.T[i + 1] = b.T[i] + kLapse[i] * dH;
    b.p[i + 1] = kLapse[i] == 0.0 ? b.p[i] * std::exp(-kGMR * dH / b.T[i])
                                  : b.p[i] * std::pow(b.T[i] / b.T[i + 1], kGMR / kLapse[i]);
  }
  return b;
}
const Bases& bases() {
  static const Bases b = make_bases();
  return b;
}

// Table 8 of the standard: M / M_0 from 80 to 86 km geometric in 0.5 km steps.
constexpr std::array<double, 13> kMolarRatio = {1.0,      0.999996, 0.999989, 0.999971, 0.999941,
                                                0.999909, 0.999870, 0.999829, 0.999786, 0.999741,
                                                0.999694, 0.999641, 0.999579};

// Table I of the standard above 86 km: geometric altitude (km), pressure (Pa), mean molar mass
// M (kg/kmol).
struct UpperRow {
  double z_km, p_Pa, M;
};
constexpr UpperRow kUpper[] = {
    {86, 3.7338e-1, 28.95},  {87, 3.1259e-1, 28.95},  {88, 2.6173e-1, 28.94},
    {89, 2.1919e-1, 28.93},  {90, 1.8359e-1, 28.91},  {91, 1.5381e-1, 28.89},
    {93, 1.0801e-1, 28.82},  {95, 7.5966e-2, 28.73},  {97, 5.3571e-2, 28.62},
    {99, 3.7948e-2, 28.48},  {100, 3.2011e-2, 28.40}, {101, 2.7192e-2, 28.30},
    {103, 1.9742e-2, 28.10}, {105, 1.4477e-2, 27.88}, {107, 1.0751e-2, 27.64},
    {109, 8.1142e-3, 27.39}, {110, 7.1042e-3, 27.27}, {111, 6.2614e-3, 27.14},
    {112, 5.5547e-3, 27.02}, {113, 4.9570e-3, 26.90}, {114, 4.4473e-3, 26.79},
    {115, 4.0096e-3, 26.68}, {116, 3.6312e-3, 26.58}, {117, 3.3022e-3, 26.48},
    {118, 3.0144e-3, 26.38}, {119, 2.7615e-3, 26.29}, {120, 2.5382e-3, 26.20},
    {125, 1.7354e-3, 25.80}, {130, 1.2505e-3, 25.44}, {135, 9.3568e-4, 25.09},
    {140, 7.2028e-4, 24.75}, {145, 5.6691e-4, 24.42}, {150, 4.5422e-4, 24.10},
    {160, 3.0395e-4, 23.49}, {170, 2.1210e-4, 22.90}, {180, 1.5271e-4, 22.34},
    {190, 1.1266e-4, 21.81}, {200, 8.4736e-5, 21.30}, {210, 6.4756e-5, 20.83},
    {220, 5.0149e-5, 20.37}, {230, 3.9276e-5, 19.95}, {240, 3.1059e-5, 19.56},
    {250, 2.4767e-5, 19.19}, {260, 1.9894e-5, 18.85}, {270, 1.6083e-5, 18.53},
    {280, 1.3076e-5, 18.24}, {290, 1.0683e-5, 17.97}, {300, 8.7704e-6, 17.73},
    {310, 7.2285e-6, 17.50}, {320, 5.9796e-6, 17.29}, {330, 4.9630e-6, 17.09},
    {340, 4.1320e-6, 16.91}, {350, 3.4498e-6, 16.74}, {360, 2.8878e-6, 16.57},
    {370, 2.4234e-6, 16.42}, {380, 2.0384e-6, 16.27}, {390, 1.7184e-6, 16.13},
    {400, 1.4518e-6, 15.98}, {410, 1.2291e-6, 15.84}, {420, 1.0427e-6, 15.70},
    {430, 8.8645e-7, 15.55}, {440, 7.5517e-7, 15.40}, {450, 6.4468e-7, 15.25},
    {460, 5.5155e-7, 15.08}, {470, 4.7292e-7, 14.91}, {480, 4.0642e-7, 14.73},
    {490, 3.5011e-7, 14.54}, {500, 3.0236e-7, 14.33}, {525, 2.1200e-7, 13.76},
    {550, 1.5137e-7, 13.09}, {575, 1.1028e-7, 12.34}, {600, 8.2130e-8, 11.51},
    {625, 6.2601e-8, 10.62}, {650, 4.8865e-8, 9.72},  {675, 3.9048e-8, 8.83},
    {700, 3.1908e-8, 8.00},  {725, 2.6611e-8, 7.24},  {750, 2.2599e-8, 6.58},
    {775, 1.9493e-8, 6.01},  {800, 1.7036e-8, 5.54},  {825, 1.5051e-8, 5.16},
    {850, 1.3415e-8, 4.85},  {875, 1.2043e-8, 4.60},  {900, 1.0873e-8, 4.40},
    {925, 9.8635e-9, 4.25},  {950, 8.9816e-9, 4.12},  {975, 8.2043e-9, 4.02},
    {1000, 7.5138e-9, 3.94},
};

// Kinetic temperature above 86 km, Eqs. 25-31 of the standard (z in km).
double upper_temperature(double z_km) {
  if (z_km < 91.0) {
    return 186.8673;  // Eq. 25: isothermal 86-91 km
  }
  if (z_km < 110.0) {
    // Eq. 27: elliptical segment, T_c = 263.1905 K, A = -76.3232 K, a = -19.9429 km.
    const double x = (z_km - 91.0) / -19.9429;
    return 263.1905 - 76.3232 * std::sqrt(std::max(0.0, 1.0 - x * x));
  }
  if (z_km < 120.0) {
    return 240.0 + 12.0 * (z_km - 110.0);  // Eq. 29: 12 K/km
  }
  // Eq. 31: T = T_inf - (T_inf - T_10) exp(-lambda xi), xi = (z - z_10)(r_0 + z_10)/(r_0 + z).
  const double r0 = kEarthRadius / 1000.0;
  const double xi = (z_km - 120.0) * (r0 + 120.0) / (r0 + z_km);
  return 1000.0 - (1000.0 - 360.0) * std::exp(-0.01875 * xi);
}

// Hydrostatic balance of the gas, d ln p / dz = -g(z) M / (R* T) with g = g_0 (r_0/(r_0+z))^2,
// the closed-form T and M linear between rows a and b: its integrand (1/m) at z_km.
double hydrostatic_rate(const UpperRow& a, const UpperRow& b, double z_km) {
  const double u = (z_km - a.z_km) / (b.z_km - a.z_km);
  const double M = ((1.0 - u) * a.M + u * b.M) * 1e-3;  // kg/mol, linear between the rows
  const double x = kEarthRadius / (kEarthRadius + z_km * 1000.0);
  return kG0 * x * x * M / (kGasConstant * upper_temperature(z_km));
}

// The integral of hydrostatic_rate from row a's altitude to z_km (dimensionless: a ln p drop).
// Quadrature: 7-point Gauss-Legendre (Boost.Math), exact to degree 13; the integrand is smooth
// between rows (T's formulas change at rows), so it agrees with a 30-point rule to 4e-15 in p.
double hydrostatic_drop(const UpperRow& a, const UpperRow& b, double z_km) {
  return boost::math::quadrature::gauss<double, 7>::integrate(
             [&](double zk) { return hydrostatic_rate(a, b, zk); }, a.z_km, z_km) *
         1000.0;
}

// The drop across each whole row interval, computed once.
const std::vector<double>& row_drops() {
  static const std::vector<double> drops = [] {
    std::vector<double> d;
    for (std::size_t i = 0; i + 1 < std::size(kUpper); ++i)
      d.push_back(hydrostatic_drop(kUpper[i], kUpper[i + 1], kUpper[i + 1].z_km));
    return d;
  }();
  return drops;
}

AirState upper_air(double z_m) {
  const double z_km = z_m / 1000.0;
  const auto* end = std::end(kUpper);
  const auto* hi = std::upper_bound(std::begin(kUpper), end, z_km,
                                    [](double z, const UpperRow& r) { return z < r.z_km; });
  if (hi == end) {
    --hi;  // z = 1000 km exactly
  }
  const UpperRow& a = *(hi - 1);
  const UpperRow& b = *hi;
  const double w = (z_km - a.z_km) / (b.z_km - a.z_km);
  // ln p integrated up from the row below (ln p_a - I(a, z)) and down from the row above
  // (ln p_b + I(z, b) = ln p_b + I(a, b) - I(a, z)), blended linearly in ln p so that the
  // table's rows are met exactly.
  const double drop = hydrostatic_drop(a, b, z_km);
  const double across = row_drops()[static_cast<std::size_t>(hi - std::begin(kUpper)) - 1];
  const double p = std::exp((1.0 - w) * std::log(a.p_Pa) + w * (std::log(b.p_Pa) + across) - drop);
  auto molar_mass = [&](double zk) {  // kg/mol, linear between the rows
    const double u = (zk - a.z_km) / (b.z_km - a.z_km);
    return ((1.0 - u) * a.M + u * b.M) * 1e-3;
  };
  const double M = molar_mass(z_km);
  const double T = upper_temperature(z_km);
  AirState s{};
  s.temperature_K = T;
  s.pressure_Pa = p;
  s.density_kg_m3 = p * M / (kGasConstant * T);                        // Eq. 42 with M
  s.speed_of_sound_m_s = std::sqrt(kAirGamma * kGasConstant * T / M);  // ideal gas
  return s;
}

}  // namespace

double geopotential_altitude(double z_m) {
  return kEarthRadius * z_m / (kEarthRadius + z_m);  // Eq. 18
}

AirState us1976_air(double z_m) {
  if (std::isnan(z_m)) {
    throw PhysicsError(
        "the air was asked for at an altitude that is not a number: the flight's state left the "
        "range of doubles");
  }
  if (!(z_m >= kMinAltitude && z_m <= kMaxAltitude)) {
    throw PhysicsError(fmt::format(
        "geometric altitude {} m is outside the U.S. Standard Atmosphere 1976 (-5 km to 1000 km)",
        z_m));
  }
  if (z_m >= kLayerTop) {
    return upper_air(z_m);
  }
  const Bases& b = bases();
  const double H = geopotential_altitude(z_m);
  std::size_t i = 0;
  while (i + 1 < b.T.size() && H >= kBaseH[i + 1]) {
    ++i;
  }
  const double dH = H - kBaseH[i];
  const double T_M = b.T[i] + kLapse[i] * dH;                                             // Eq. 23
  const double p = kLapse[i] == 0.0 ? b.p[i] * std::exp(-kGMR * dH / b.T[i])              // Eq. 33b
                                    : b.p[i] * std::pow(b.T[i] / T_M, kGMR / kLapse[i]);  // 33a
  double ratio = 1.0;  // M / M_0, Table 8 (80-86 km)
  if (z_m > 80000.0) {
    const double x = (z_m - 80000.0) / 500.0;
    const auto k = std::min<std::size_t>(static_cast<std::size_t>(x), kMolarRatio.size() - 2);
    const double w = x - static_cast<double>(k);
    ratio = (1.0 - w) * kMolarRatio[k] + w * kMolarRatio[k + 1];
  }
  AirState s{};
  s.temperature_K = T_M * ratio;  // kinetic temperature
  s.pressure_Pa = p;
  s.density_kg_m3 = p * kMolarMass / (kGasConstant * T_M);                        // Eq. 42
  s.speed_of_sound_m_s = std::sqrt(kAirGamma * kGasConstant * T_M / kMolarMass);  // Eq. 50
  return s;
}

UsStandardAtmosphere1976::UsStandardAtmosphere1976(double launch_altitude_m)
    : launch_altitude_m_(launch_altitude_m) {
  if (!(launch_altitude_m >= kMinAltitude && launch_altitude_m < kMaxAltitude)) {
    throw std::invalid_argument(
        "UsStandardAtmosphere1976: the launch altitude must be in [-5000 m, 1000 km)");
  }
}

AirState UsStandardAtmosphere1976::at(double h_m) const {
  const double z = launch_altitude_m_ + h_m;
  if (z > kMaxAltitude) {
    // Above the standard's top: a vacuum (no pressure, no density), the temperature and speed
    // of sound held at the top's so that a Mach number stays defined (it multiplies no air).
    static const AirState top = us1976_air(kMaxAltitude);
    AirState vacuum = top;
    vacuum.pressure_Pa = 0.0;
    vacuum.density_kg_m3 = 0.0;
    return vacuum;
  }
  return us1976_air(z);  // throws below -5 km
}

std::vector<double> UsStandardAtmosphere1976::kinks() const {
  std::vector<double> z;
  for (std::size_t i = 1; i + 1 < kBaseH.size(); ++i)  // the layers' bases, geometric (Eq. 18)
    z.push_back(kEarthRadius * kBaseH[i] / (kEarthRadius - kBaseH[i]));
  for (std::size_t k = 0; k + 1 < kMolarRatio.size(); ++k)  // Table 8: 80 to 85.5 km
    z.push_back(80000.0 + 500.0 * static_cast<double>(k));
  for (const UpperRow& row : kUpper)  // Table I: 86 to 1000 km
    z.push_back(row.z_km * 1000.0);
  for (double& h : z)
    h -= launch_altitude_m_;
  return z;
}

std::string UsStandardAtmosphere1976::description() const {
  return fmt::format("U.S. Standard Atmosphere 1976, launch site at {} m geometric altitude",
                     launch_altitude_m_);
}

}  // namespace apogee
