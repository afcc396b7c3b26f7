#include "prps/models/atmosphere.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace prps::models {
namespace {

// US76 constants (NOAA-S/T 76-1562, 1976).
constexpr double kUS76SeaLevelTemperature_K = 288.15;
constexpr double kUS76SeaLevelPressure_Pa = 101325.0;
constexpr double kUS76GasConstant_J_per_kg_K = 8314.32 / 28.9644;  // R* / M0
constexpr double kUS76Gravity_m_per_s2 = 9.80665;
constexpr double kUS76EarthRadius_m = 6356766.0;  // r0 for geopotential altitude
constexpr double kUS76HeatCapacityRatio = 1.4;

// US76 layer bases [geopotential m] and lapse rates [K/m] up to 84.852 km (86 km geometric);
// the last entry is the isothermal extension above the standard.
constexpr std::array<double, 8> kUS76Base_m = {0.0,     11000.0, 20000.0, 32000.0,
                                               47000.0, 51000.0, 71000.0, 84852.0};
constexpr std::array<double, 8> kUS76Lapse_K_per_m = {-0.0065, 0.0,     0.001,  0.0028,
                                                      0.0,     -0.0028, -0.002, 0.0};

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("tropical atmosphere: " + what);
}

}  // namespace

void validate(const TropicalAtmosphereParams& p) {
  require(std::isfinite(p.sea_level_temperature_K) && p.sea_level_temperature_K > 0.0,
          "sea_level_temperature_K must be finite and > 0");
  require(std::isfinite(p.sea_level_pressure_Pa) && p.sea_level_pressure_Pa > 0.0,
          "sea_level_pressure_Pa must be finite and > 0");
  require(std::isfinite(p.lapse_rate_K_per_m) && p.lapse_rate_K_per_m >= 0.0,
          "lapse_rate_K_per_m must be finite and >= 0 (temperature decreasing with altitude)");
  require(std::isfinite(p.tropopause_altitude_m) && p.tropopause_altitude_m > 0.0,
          "tropopause_altitude_m must be finite and > 0");
  require(p.sea_level_temperature_K - p.lapse_rate_K_per_m * p.tropopause_altitude_m > 0.0,
          "the temperature at the tropopause must stay > 0 K");
  require(std::isfinite(p.gas_constant_J_per_kg_K) && p.gas_constant_J_per_kg_K > 0.0,
          "gas_constant_J_per_kg_K must be finite and > 0");
  require(std::isfinite(p.gravity_m_per_s2) && p.gravity_m_per_s2 > 0.0,
          "gravity_m_per_s2 must be finite and > 0");
  require(std::isfinite(p.heat_capacity_ratio) && p.heat_capacity_ratio > 1.0,
          "heat_capacity_ratio must be finite and > 1");
}

Atmosphere::Atmosphere(AtmosphereKind kind, const TropicalAtmosphereParams& tropical)
    : kind_(kind) {
  switch (kind) {
    case AtmosphereKind::kNone:
      break;
    case AtmosphereKind::kIndianTropical:
      validate(tropical);
      gas_constant_J_per_kg_K_ = tropical.gas_constant_J_per_kg_K;
      gravity_m_per_s2_ = tropical.gravity_m_per_s2;
      heat_capacity_ratio_ = tropical.heat_capacity_ratio;
      layers_[0] = {0.0, tropical.sea_level_temperature_K, -tropical.lapse_rate_K_per_m,
                    tropical.sea_level_pressure_Pa};
      layer_constants(layers_[0]);
      layer_count_ = 1;
      add_layer(tropical.tropopause_altitude_m, 0.0);
      break;
    case AtmosphereKind::kUS76:
      uses_geopotential_ = true;
      gas_constant_J_per_kg_K_ = kUS76GasConstant_J_per_kg_K;
      gravity_m_per_s2_ = kUS76Gravity_m_per_s2;
      heat_capacity_ratio_ = kUS76HeatCapacityRatio;
      layers_[0] = {0.0, kUS76SeaLevelTemperature_K, kUS76Lapse_K_per_m[0],
                    kUS76SeaLevelPressure_Pa};
      layer_constants(layers_[0]);
      layer_count_ = 1;
      for (std::size_t i = 1; i < kUS76Base_m.size(); ++i) {
        add_layer(kUS76Base_m[i], kUS76Lapse_K_per_m[i]);
      }
      break;
  }
}

void Atmosphere::add_layer(double base_geopotential_m, double lapse_K_per_m) {
  // The new layer starts where the previous one ends: continuous temperature and pressure.
  const Layer& below = layers_[layer_count_ - 1];
  const double dh = base_geopotential_m - below.base_geopotential_m;
  const double temperature = below.base_temperature_K + below.lapse_K_per_m * dh;
  const double pressure = pressure_in_layer(below, dh, temperature);
  layers_[layer_count_] = {base_geopotential_m, temperature, lapse_K_per_m, pressure};
  layer_constants(layers_[layer_count_]);
  ++layer_count_;
}

double Atmosphere::pressure_in_layer(const Layer& layer, double dh, double temperature) const {
  // Hydrostatic equilibrium of a perfect gas: dp/dH = -ρ g, ρ = p / (R T).
  if (layer.lapse_K_per_m == 0.0) {
    return layer.base_pressure_Pa *
           std::exp(-gravity_m_per_s2_ * dh / (gas_constant_J_per_kg_K_ * temperature));
  }
  // (T/T_b)^n as exp(n ln(T/T_b)): the same value to a few ulps at two thirds of pow's cost.
  return layer.base_pressure_Pa *
         std::exp(layer.exponent * std::log(temperature * layer.inv_base_temperature));
}

void Atmosphere::layer_constants(Layer& layer) const {
  layer.exponent = layer.lapse_K_per_m == 0.0
                       ? 0.0
                       : -gravity_m_per_s2_ / (gas_constant_J_per_kg_K_ * layer.lapse_K_per_m);
  layer.inv_base_temperature = 1.0 / layer.base_temperature_K;
}

AtmosphereSample Atmosphere::sample_geopotential(double h) const {
  AtmosphereSample out;
  if (layer_count_ == 0) return out;

  // Find the layer; below the first base the first layer is extrapolated.
  int i = layer_count_ - 1;
  while (i > 0 && h < layers_[i].base_geopotential_m) --i;
  const Layer& layer = layers_[i];
  const double g = gravity_m_per_s2_;
  const double gas_r = gas_constant_J_per_kg_K_;
  const double dh = h - layer.base_geopotential_m;

  const double temperature = layer.base_temperature_K + layer.lapse_K_per_m * dh;
  const double pressure = pressure_in_layer(layer, dh, temperature);
  // ρ ∝ T^(n - 1) with dT/dH = lapse in a gradient layer; ρ ∝ exp(-g H / (R T)) if isothermal.
  const double dlnrho_dh = layer.lapse_K_per_m == 0.0
                               ? -g / (gas_r * temperature)
                               : (layer.exponent - 1.0) * layer.lapse_K_per_m / temperature;
  out.temperature_K = temperature;
  out.pressure_Pa = pressure;
  out.density_kg_per_m3 = pressure / (gas_r * temperature);
  out.speed_of_sound_m_per_s = std::sqrt(heat_capacity_ratio_ * gas_r * temperature);
  out.density_gradient_kg_per_m4 = out.density_kg_per_m3 * dlnrho_dh;
  return out;
}

std::array<double, 8> Atmosphere::layer_bases_m(int& count) const {
  static_assert(kMaxLayers <= 8);
  std::array<double, 8> out{};
  count = 0;
  for (int i = 1; i < layer_count_; ++i) {
    const double H = layers_[i].base_geopotential_m;
    // US76: h = r0 H / (r0 - H), the inverse of H = r0 h / (r0 + h).
    out[count++] = uses_geopotential_ ? kUS76EarthRadius_m * H / (kUS76EarthRadius_m - H) : H;
  }
  return out;
}

AtmosphereSample Atmosphere::sample(double altitude_m) const {
  if (!uses_geopotential_) return sample_geopotential(altitude_m);
  // US76: geopotential H = r0 h / (r0 + h), dH/dh = (r0 / (r0 + h))².
  const double ratio = kUS76EarthRadius_m / (kUS76EarthRadius_m + altitude_m);
  AtmosphereSample out = sample_geopotential(ratio * altitude_m);
  out.density_gradient_kg_per_m4 *= ratio * ratio;
  return out;
}

}  // namespace prps::models
