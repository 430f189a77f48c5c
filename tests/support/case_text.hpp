#pragma once
// The head of a small 2D or 3D case file (water, gravity, a spacing, a short run) for tests that
// build a scene from text; the walls, the water and any other keys follow it.
#include <string>

namespace mpsdem::testing {

// `numerics_extra`: more lines of the [numerics] table.
inline std::string case_head(int dimension, double spacing, const std::string& numerics_extra,
                             const std::string& gravity) {
  return R"(
[case]
dimension = )" + std::to_string(dimension) + R"(
[fluid]
density = 1000.0
viscosity = 1.0e-6
[physics]
gravity = )" + gravity + R"(
[numerics]
spacing = )" + std::to_string(spacing) + "\n" + numerics_extra + R"(
[time]
end = 0.1
dt = 1.0e-3
[output]
interval = 0.1
)";
}

inline std::string case_head_2d(double spacing, const std::string& numerics_extra = "",
                                const std::string& gravity = "[0.0, -9.81]") {
  return case_head(2, spacing, numerics_extra, gravity);
}

inline std::string case_head_3d(double spacing, const std::string& numerics_extra = "") {
  return case_head(3, spacing, numerics_extra, "[0.0, 0.0, -9.81]");
}

// A 3D box tank from the origin to `tank_max`, water from the origin to `water_max` (TOML arrays,
// e.g. "[0.4, 0.4, 0.4]"; an empty `water_max`: no water).
inline std::string box_tank_3d(const std::string& tank_max, const std::string& water_max = "") {
  std::string text = "\n[[walls]]\nname = \"tank\"\ntype = \"box_tank\"\nmin = [0.0, 0.0, 0.0]\nmax = " + tank_max + "\n";
  if (!water_max.empty()) text += "[[fluid_regions]]\nmin = [0.0, 0.0, 0.0]\nmax = " + water_max + "\n";
  return text;
}

// A 2D open tank [0, width] x [0, height], water from the floor to `depth`.
inline std::string open_tank_2d(double width, double height, double depth) {
  const std::string w = std::to_string(width), h = std::to_string(height);
  return "\n[[walls]]\nname = \"tank\"\npoints = [[0.0, " + h + "], [0.0, 0.0], [" + w + ", 0.0], [" + w + ", " + h +
         "]]\n[[fluid_regions]]\nmin = [0.0, 0.0]\nmax = [" + w + ", " + std::to_string(depth) + "]\n";
}

}  // namespace mpsdem::testing
