#pragma once
// Terrain pieces besides the cosine bumps (world_objects.h): slopes, steps and friction patches
// (docs/simulation.md, "Terrain"). World frame W (z up, the robot's paths along +x), SI units.
// Slopes and steps are static boxes whose top face is the surface (margin 0), like the bumps'
// chords, so the wheels' contact sees them; they are unions of solids on the plane z = 0, never
// below it. A friction patch changes no geometry: it sets the wheel-terrain coefficient of a
// wheel whose centre is over it.

#include <string>

namespace wbcd::sim {

/// Lateral extent of a piece: |y - y_center_m| <= half_width_m [m]. The default spans both
/// wheel tracks; a piece under one side's wheels only has y_center_m at that track (TowrISIR's
/// wheel centres are at y = +-0.25 m at the nominal posture, docs/robot-model.md) and a
/// half_width_m below it.
struct LateralExtent {
  double y_center_m = 0.0;
  double half_width_m = 3.0;  ///< > 0
  bool Contains(double y_m) const;
};

/// A ramp rising from the ground at x_start_m with angle_rad over length_m (measured along x),
/// then a plateau at the ramp's top height, length_m tan(angle_rad), for plateau_length_m.
/// The profile kinks at the foot and at the top (no rounding).
struct SlopeParams {
  double x_start_m = 1.0;
  double angle_rad = 0.05;          ///< (0, 0.5]: up along +x
  double length_m = 2.0;            ///< > 0
  double plateau_length_m = 100.0;  ///< >= 0
  LateralExtent lateral;
  double top_height_m() const;
};

/// A step up of height_m at x_m: a block from x_m to x_m + length_m with a sharp edge.
struct StepParams {
  double x_m = 1.0;
  double height_m = 0.02;   ///< > 0 [m]
  double length_m = 100.0;  ///< > 0 [m]
  LateralExtent lateral;
};

/// The wheel-terrain Coulomb coefficient over x_start_m <= x <= x_end_m (and the lateral
/// extent), instead of the wheel's world coefficient, decided per wheel from its centre's (x, y)
/// before every step. Of overlapping patches the last listed wins.
struct FrictionPatchParams {
  double x_start_m = 1.0;
  double x_end_m = 2.0;   ///< > x_start_m
  double friction = 0.2;  ///< >= 0 [-]
  LateralExtent lateral;
  bool Contains(double x_m, double y_m) const {
    return x_m >= x_start_m && x_m <= x_end_m && lateral.Contains(y_m);
  }
};

/// Throws wbc::ConfigError naming the field (prefix `what`, e.g. "slopes[0]").
void Validate(const SlopeParams& p, const std::string& what);
void Validate(const StepParams& p, const std::string& what);
void Validate(const FrictionPatchParams& p, const std::string& what);

}  // namespace wbcd::sim
