#pragma once
// The realism knobs of the simulated camera and flight, and the presets that set them all.
//   clean: ideal pinhole-plus-calibrated-lens images, static light, no noise (tests, accuracy)
//   paper: like the paper's flights: short-exposure blur, mild noise and vignetting, a
//          gentle light gradient, stream compression, slight vibration, rare frame drops
//   hard:  long exposure, low light and strong noise, strong gradients and vibration, heavy
//          compression, poles in front of the markers, frequent drops

#include <string>
#include <vector>

namespace yolotag::sim {

struct Realism {
  double exposure_ms = 0.0;            // motion blur: exposure time, milliseconds
  double read_noise = 0.0;             // sensor noise sigma, grey levels
  double shot_noise = 0.0;             // signal-dependent noise variance per grey level
  double gain = 1.0;                   // exposure multiplier (< 1: low light)
  double gain_variation = 0.0;         // slow auto-exposure/illumination drift, fraction
  double vignetting = 0.0;             // darkening at the image corners, fraction
  double illumination_gradient = 0.0;  // daylight from one side across the room, relative
  double optics_blur_px = 0.0;         // lens point-spread sigma, pixels
  int jpeg_quality = 0;                // compression artefacts: JPEG quality, 0 = off
  int occluders = 0;                   // poles between the flight area and the markers
  double vibration_deg = 0.0;          // body vibration, RMS degrees per axis
  double vibration_mm = 0.0;           // body vibration, RMS millimetres per axis
  double drop_probability = 0.0;       // chance that a frame never arrives
  double distortion_scale = 1.0;       // true lens distortion / calibrated distortion
};

const std::vector<std::string>& preset_names();
// Throws std::invalid_argument for an unknown name.
Realism make_preset(const std::string& name);

// One knob, for the plugin's schema and overrides: name, range, doc, and accessors.
struct RealismKnob {
  const char* name;
  bool is_int;
  double min, max;
  const char* doc;
  double Realism::*dvalue;  // when !is_int
  int Realism::*ivalue;     // when is_int
};
const std::vector<RealismKnob>& realism_knobs();

}  // namespace yolotag::sim
