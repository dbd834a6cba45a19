#include "realism.hpp"

#include <stdexcept>

namespace yolotag::sim {

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names = {"clean", "paper", "hard"};
  return names;
}

Realism make_preset(const std::string& name) {
  Realism r;
  if (name == "clean") return r;
  if (name == "paper") {
    r.exposure_ms = 8.0;
    r.read_noise = 1.5;
    r.shot_noise = 0.04;
    r.gain_variation = 0.05;
    r.vignetting = 0.25;
    r.illumination_gradient = 0.25;
    r.optics_blur_px = 0.5;
    r.jpeg_quality = 85;
    r.vibration_deg = 0.15;
    r.vibration_mm = 0.5;
    r.drop_probability = 0.01;
    return r;
  }
  if (name == "hard") {
    r.exposure_ms = 20.0;
    r.read_noise = 5.0;
    r.shot_noise = 0.15;
    r.gain = 0.45;
    r.gain_variation = 0.2;
    r.vignetting = 0.45;
    r.illumination_gradient = 0.6;
    r.optics_blur_px = 0.9;
    r.jpeg_quality = 50;
    r.occluders = 4;
    r.vibration_deg = 0.3;
    r.vibration_mm = 2.0;
    r.drop_probability = 0.08;
    return r;
  }
  throw std::invalid_argument("unknown preset '" + name + "' (clean, paper, hard)");
}

const std::vector<RealismKnob>& realism_knobs() {
  static const std::vector<RealismKnob> knobs = {
      {"exposure_ms", false, 0, 100, "exposure time for motion blur, ms (0 = sharp)", &Realism::exposure_ms, nullptr},
      {"read_noise", false, 0, 50, "sensor noise sigma, grey levels", &Realism::read_noise, nullptr},
      {"shot_noise", false, 0, 5, "signal-dependent noise variance per grey level", &Realism::shot_noise, nullptr},
      {"gain", false, 0.05, 4, "exposure multiplier (< 1 = low light)", &Realism::gain, nullptr},
      {"gain_variation", false, 0, 0.9, "slow exposure/illumination drift, fraction", &Realism::gain_variation, nullptr},
      {"vignetting", false, 0, 0.9, "darkening at the image corners, fraction", &Realism::vignetting, nullptr},
      {"illumination_gradient", false, 0, 0.95, "side light: brightness x(1 + g) at x = room_min .. x(1 - g) at room_max",
       &Realism::illumination_gradient, nullptr},
      {"optics_blur_px", false, 0, 5, "lens point-spread sigma, pixels", &Realism::optics_blur_px, nullptr},
      {"jpeg_quality", true, 0, 100, "compression artefacts: JPEG quality (0 = off)", nullptr, &Realism::jpeg_quality},
      {"occluders", true, 0, 50, "poles standing between the flight area and the markers", nullptr, &Realism::occluders},
      {"vibration_deg", false, 0, 10, "body vibration, RMS degrees per axis", &Realism::vibration_deg, nullptr},
      {"vibration_mm", false, 0, 50, "body vibration, RMS millimetres per axis", &Realism::vibration_mm, nullptr},
      {"drop_probability", false, 0, 0.9, "probability that a frame is dropped", &Realism::drop_probability, nullptr},
      {"distortion_scale", false, 0, 10,
       "true lens distortion as a multiple of the calibration's (1 = calibration exact)", &Realism::distortion_scale,
       nullptr},
  };
  return knobs;
}

}  // namespace yolotag::sim
