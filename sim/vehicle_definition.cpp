#include "sim/vehicle_definition.h"

#include <charconv>
#include <cmath>
#include <map>
#include <stdexcept>
#include <vector>

#include "validation/field_error.h"

namespace subfdc::sim {

// The text of sim/data/npsauv2.vehicle, compiled in by CMake (npsauv2_vehicle_text.cpp.in).
extern const char kNpsAuv2VehicleText[];

namespace {

using DoubleField = double VehicleDefinition::*;

struct NamedDouble {
  const char* key;
  DoubleField field;
};

constexpr NamedDouble kBodyFields[] = {
    {"length_m", &VehicleDefinition::length_m},
    {"weight_n", &VehicleDefinition::weight_n},
    {"buoyancy_n", &VehicleDefinition::buoyancy_n},
    {"x_g_m", &VehicleDefinition::x_g_m},
    {"y_g_m", &VehicleDefinition::y_g_m},
    {"z_g_m", &VehicleDefinition::z_g_m},
    {"x_b_m", &VehicleDefinition::x_b_m},
    {"y_b_m", &VehicleDefinition::y_b_m},
    {"z_b_m", &VehicleDefinition::z_b_m},
    {"i_x_kgm2", &VehicleDefinition::i_x_kgm2},
    {"i_y_kgm2", &VehicleDefinition::i_y_kgm2},
    {"i_z_kgm2", &VehicleDefinition::i_z_kgm2},
    {"i_xy_kgm2", &VehicleDefinition::i_xy_kgm2},
    {"i_yz_kgm2", &VehicleDefinition::i_yz_kgm2},
    {"i_xz_kgm2", &VehicleDefinition::i_xz_kgm2},
    {"cd_y", &VehicleDefinition::cd_y},
    {"cd_z", &VehicleDefinition::cd_z},
    {"mean_height_m", &VehicleDefinition::mean_height_m},
    {"mean_breadth_m", &VehicleDefinition::mean_breadth_m},
    {"cd0", &VehicleDefinition::cd0},
    {"prop_advance_coefficient", &VehicleDefinition::prop_advance_coefficient},
    {"prop_thrust_coefficient", &VehicleDefinition::prop_thrust_coefficient},
};

#define SUBFDC_HYDRO(name) \
  { #name, &HydrodynamicDerivatives::name }
constexpr HydrodynamicDerivativeField kHydroFields[] = {
    SUBFDC_HYDRO(Xpp),    SUBFDC_HYDRO(Xqq),   SUBFDC_HYDRO(Xrr),   SUBFDC_HYDRO(Xpr),
    SUBFDC_HYDRO(Xudot),  SUBFDC_HYDRO(Xwq),   SUBFDC_HYDRO(Xvp),   SUBFDC_HYDRO(Xvr),
    SUBFDC_HYDRO(Xqds),   SUBFDC_HYDRO(Xqdb2), SUBFDC_HYDRO(Xrdr),  SUBFDC_HYDRO(Xvv),
    SUBFDC_HYDRO(Xww),    SUBFDC_HYDRO(Xvdr),  SUBFDC_HYDRO(Xwds),  SUBFDC_HYDRO(Xwdb2),
    SUBFDC_HYDRO(Xdsds),  SUBFDC_HYDRO(Xdrdr), SUBFDC_HYDRO(Xqdsn), SUBFDC_HYDRO(Xwdsn),
    SUBFDC_HYDRO(Xdsdsn), SUBFDC_HYDRO(Ypdot), SUBFDC_HYDRO(Yrdot), SUBFDC_HYDRO(Ypq),
    SUBFDC_HYDRO(Yqr),    SUBFDC_HYDRO(Yvdot), SUBFDC_HYDRO(Yp),    SUBFDC_HYDRO(Yr),
    SUBFDC_HYDRO(Yvq),    SUBFDC_HYDRO(Ywp),   SUBFDC_HYDRO(Ywr),   SUBFDC_HYDRO(Yv),
    SUBFDC_HYDRO(Yvw),    SUBFDC_HYDRO(Ydr),   SUBFDC_HYDRO(Zqdot), SUBFDC_HYDRO(Zpp),
    SUBFDC_HYDRO(Zpr),    SUBFDC_HYDRO(Zrr),   SUBFDC_HYDRO(Zwdot), SUBFDC_HYDRO(Zq),
    SUBFDC_HYDRO(Zvp),    SUBFDC_HYDRO(Zvr),   SUBFDC_HYDRO(Zw),    SUBFDC_HYDRO(Zvv),
    SUBFDC_HYDRO(Zds),    SUBFDC_HYDRO(Zdb2),  SUBFDC_HYDRO(Zqn),   SUBFDC_HYDRO(Zwn),
    SUBFDC_HYDRO(Zdsn),   SUBFDC_HYDRO(Kpdot), SUBFDC_HYDRO(Krdot), SUBFDC_HYDRO(Kpq),
    SUBFDC_HYDRO(Kqr),    SUBFDC_HYDRO(Kvdot), SUBFDC_HYDRO(Kp),    SUBFDC_HYDRO(Kr),
    SUBFDC_HYDRO(Kvq),    SUBFDC_HYDRO(Kwp),   SUBFDC_HYDRO(Kwr),   SUBFDC_HYDRO(Kv),
    SUBFDC_HYDRO(Kvw),    SUBFDC_HYDRO(Kdb2),  SUBFDC_HYDRO(Kpn),   SUBFDC_HYDRO(Kprop),
    SUBFDC_HYDRO(Mqdot),  SUBFDC_HYDRO(Mpp),   SUBFDC_HYDRO(Mpr),   SUBFDC_HYDRO(Mrr),
    SUBFDC_HYDRO(Mwdot),  SUBFDC_HYDRO(Muq),   SUBFDC_HYDRO(Mvp),   SUBFDC_HYDRO(Mvr),
    SUBFDC_HYDRO(Muw),    SUBFDC_HYDRO(Mvv),   SUBFDC_HYDRO(Mds),   SUBFDC_HYDRO(Mdb2),
    SUBFDC_HYDRO(Mqn),    SUBFDC_HYDRO(Mwn),   SUBFDC_HYDRO(Mdsn),  SUBFDC_HYDRO(Npdot),
    SUBFDC_HYDRO(Nrdot),  SUBFDC_HYDRO(Npq),   SUBFDC_HYDRO(Nqr),   SUBFDC_HYDRO(Nvdot),
    SUBFDC_HYDRO(Np),     SUBFDC_HYDRO(Nr),    SUBFDC_HYDRO(Nvq),   SUBFDC_HYDRO(Nwp),
    SUBFDC_HYDRO(Nwr),    SUBFDC_HYDRO(Nv),    SUBFDC_HYDRO(Nvw),   SUBFDC_HYDRO(Ndr),
    SUBFDC_HYDRO(Nprop),
};
#undef SUBFDC_HYDRO

constexpr const char* kStripCountKey = "strip_count";

std::string_view Trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

[[noreturn]] void Fail(std::string_view source, int line, const std::string& what) {
  throw std::invalid_argument(std::string(source) + ":" + std::to_string(line) + ": " + what);
}

double ParseFiniteNumber(std::string_view text, std::string_view source, int line,
                         std::string_view key) {
  double value = 0.0;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) {
    Fail(source, line,
         "value of '" + std::string(key) + "' is '" + std::string(text) +
             "': it must be a finite number");
  }
  return value;
}

void RequirePositive(double value, const char* field) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw FieldError({field}, std::string("vehicle field '") + field + "' is " +
                                  std::to_string(value) + ": it must be finite and positive");
  }
}

}  // namespace

std::span<const HydrodynamicDerivativeField> HydrodynamicDerivativeFields() {
  return kHydroFields;
}

void VehicleDefinition::Validate() const {
  for (const auto& f : kBodyFields) {
    if (!std::isfinite(this->*f.field)) {
      throw FieldError({f.key}, std::string("vehicle field '") + f.key + "' is not finite");
    }
  }
  for (const auto& f : kHydroFields) {
    if (!std::isfinite(hydro.*f.field)) {
      throw FieldError({"hydro", f.key},
                       std::string("vehicle derivative '") + f.key + "' is not finite");
    }
  }
  RequirePositive(length_m, "length_m");
  RequirePositive(weight_n, "weight_n");
  RequirePositive(buoyancy_n, "buoyancy_n");
  RequirePositive(i_x_kgm2, "i_x_kgm2");
  RequirePositive(i_y_kgm2, "i_y_kgm2");
  RequirePositive(i_z_kgm2, "i_z_kgm2");
  if (strip_count < 1 || strip_count > 1000) {
    throw FieldError({"strip_count"}, "vehicle field 'strip_count' is " +
                                          std::to_string(strip_count) +
                                          ": it must be between 1 and 1000");
  }
}

VehicleDefinition ParseVehicleDefinition(std::string_view text, std::string_view source_name) {
  std::map<std::string, std::pair<std::string, int>, std::less<>> entries;  // key -> value, line
  int line_number = 0;
  while (!text.empty()) {
    ++line_number;
    const auto newline = text.find('\n');
    std::string_view line = text.substr(0, newline);
    text = newline == std::string_view::npos ? std::string_view{} : text.substr(newline + 1);
    if (const auto hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    line = Trim(line);
    if (line.empty()) continue;
    if (line.front() == '[') {
      if (line.back() != ']') Fail(source_name, line_number, "section header lacks ']'");
      continue;  // Sections group keys for the reader; keys are unique across the file.
    }
    const auto eq = line.find('=');
    if (eq == std::string_view::npos) {
      Fail(source_name, line_number, "expected 'key = value', got '" + std::string(line) + "'");
    }
    const std::string key(Trim(line.substr(0, eq)));
    const std::string value(Trim(line.substr(eq + 1)));
    if (key.empty() || value.empty()) Fail(source_name, line_number, "empty key or value");
    if (!entries.emplace(key, std::make_pair(value, line_number)).second) {
      Fail(source_name, line_number, "key '" + key + "' appears more than once");
    }
  }

  VehicleDefinition vehicle{};
  vehicle.name = std::string(source_name);
  auto take = [&](const char* key) -> double {
    const auto it = entries.find(key);
    if (it == entries.end())
      Fail(source_name, line_number, std::string("missing key '") + key + "'");
    const double value = ParseFiniteNumber(it->second.first, source_name, it->second.second, key);
    entries.erase(it);
    return value;
  };
  for (const auto& f : kBodyFields) vehicle.*f.field = take(f.key);
  for (const auto& f : kHydroFields) vehicle.hydro.*f.field = take(f.key);
  const double strips = take(kStripCountKey);
  if (strips != std::floor(strips)) {
    Fail(source_name, line_number, "strip_count must be a whole number");
  }
  vehicle.strip_count = static_cast<int>(std::min(strips, 1e6));
  if (!entries.empty()) {
    const auto& [key, where] = *entries.begin();
    Fail(source_name, where.second, "unknown key '" + key + "'");
  }
  vehicle.Validate();
  return vehicle;
}

const VehicleDefinition& NpsAuv2Definition() {
  static const VehicleDefinition vehicle =
      ParseVehicleDefinition(kNpsAuv2VehicleText, "npsauv2.vehicle");
  return vehicle;
}

VehicleDefinition ScaleToLength(const VehicleDefinition& vehicle, double length_m) {
  if (!(length_m > 0.0) || !std::isfinite(length_m)) {
    throw std::invalid_argument("vehicle length_m is " + std::to_string(length_m) +
                                ": it must be finite and positive");
  }
  const double s = length_m / vehicle.length_m;
  const double s3 = s * s * s;
  const double s5 = s3 * s * s;
  VehicleDefinition scaled = vehicle;
  scaled.length_m = length_m;
  scaled.weight_n *= s3;
  scaled.buoyancy_n *= s3;
  for (double VehicleDefinition::*f :
       {&VehicleDefinition::x_g_m, &VehicleDefinition::y_g_m, &VehicleDefinition::z_g_m,
        &VehicleDefinition::x_b_m, &VehicleDefinition::y_b_m, &VehicleDefinition::z_b_m,
        &VehicleDefinition::mean_height_m, &VehicleDefinition::mean_breadth_m,
        &VehicleDefinition::prop_advance_coefficient}) {
    scaled.*f *= s;
  }
  for (double VehicleDefinition::*f :
       {&VehicleDefinition::i_x_kgm2, &VehicleDefinition::i_y_kgm2, &VehicleDefinition::i_z_kgm2,
        &VehicleDefinition::i_xy_kgm2, &VehicleDefinition::i_yz_kgm2,
        &VehicleDefinition::i_xz_kgm2}) {
    scaled.*f *= s5;
  }
  return scaled;
}

}  // namespace subfdc::sim
