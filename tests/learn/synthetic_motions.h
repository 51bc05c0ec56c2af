// Synthetic motions of a 10-DOF walker for the classifier tests: walk, run,
// kick, punch and jump made from sinusoids and pulses whose spectra differ
// the way real ones do (walk: one gait cycle per clip; run: two, larger and
// with bent elbows; kick: one leg's single large pulse; punch: one arm's
// pulse with the elbow extending; jump: both legs crouching and extending
// together, arms swinging up). Every clip has a random length, phase,
// amplitude, timing, side and noise, drawn from a seed.
#pragma once

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/clip/clip.h"
#include "learn/classifier/motion_classifier.h"

namespace kinevo::learn::testing {

// DOFs: 0-2 left hip, knee, ankle; 3-5 right hip, knee, ankle;
// 6-7 left shoulder, elbow; 8-9 right shoulder, elbow.
inline constexpr int kWalkerDofs = 10;

inline std::vector<Section> WalkerSections() {
  return {{"left_leg", {0, 1, 2}},
          {"right_leg", {3, 4, 5}},
          {"left_arm", {6, 7}},
          {"right_arm", {8, 9}}};
}

class SyntheticMotions {
 public:
  explicit SyntheticMotions(unsigned seed) : rng_(seed) {}

  core::BakedClip Make(const std::string& label) {
    const int frames = Int(40, 90);
    std::vector<float> values(static_cast<size_t>(frames) * kWalkerDofs, 0.0f);
    const double pi = std::numbers::pi;
    const double a = Uniform(0.8, 1.2);         // amplitude jitter
    const double phase = Uniform(0.0, 2 * pi);  // where in the cycle the clip starts
    const double centre = Uniform(0.35, 0.65);  // timing of one-off actions
    const double width = Uniform(0.08, 0.14);
    const bool left = Int(0, 1) == 0;
    auto pulse = [&](double t, double c) { return std::exp(-std::pow((t - c) / width, 2.0)); };
    for (int f = 0; f < frames; ++f) {
      const double t = static_cast<double>(f) / (frames - 1);
      double q[kWalkerDofs] = {0, 0.05, 0, 0, 0.05, 0, 0, 0.3, 0, 0.3};
      if (label == "walk" || label == "run") {
        const bool run = label == "run";
        const double w = 2 * pi * (run ? 2.0 : 1.0) * t + phase;
        const double leg = (run ? 0.7 : 0.4) * a, knee = (run ? 1.0 : 0.5) * a;
        const double arm = (run ? 0.5 : 0.25) * a;
        q[0] = leg * std::sin(w);
        q[3] = leg * std::sin(w + pi);
        q[1] = 0.1 + knee * std::max(0.0, std::sin(w + 0.6));
        q[4] = 0.1 + knee * std::max(0.0, std::sin(w + pi + 0.6));
        q[2] = 0.2 * a * std::sin(w - 0.4);
        q[5] = 0.2 * a * std::sin(w + pi - 0.4);
        q[6] = arm * std::sin(w + pi);
        q[8] = arm * std::sin(w);
        q[7] = (run ? 1.3 : 0.3) + 0.1 * std::sin(2 * w);
        q[9] = (run ? 1.3 : 0.3) + 0.1 * std::sin(2 * w + pi);
      } else if (label == "kick") {
        const int hip = left ? 0 : 3;
        q[hip] = 1.3 * a * pulse(t, centre);
        q[hip + 1] = 0.05 + 1.0 * a * pulse(t, centre - 1.2 * width);
        q[hip + 2] = -0.3 * a * pulse(t, centre);
        q[6] = q[8] = 0.3 * a * pulse(t, centre);
      } else if (label == "punch") {
        const int shoulder = left ? 6 : 8;
        q[shoulder] = 1.4 * a * pulse(t, centre);
        q[shoulder + 1] = 1.6 - 1.5 * a * pulse(t, centre);
        q[shoulder == 6 ? 9 : 7] = 1.6;  // guard
        q[1] = q[4] = 0.3;               // slight crouch
      } else if (label == "jump") {
        const double crouch = pulse(t, centre - 1.5 * width);
        const double extend = pulse(t, centre);
        for (int hip : {0, 3}) {
          q[hip] = 0.8 * a * crouch - 0.2 * a * extend;
          q[hip + 1] = 0.05 + 1.4 * a * crouch;
          q[hip + 2] = 0.5 * a * crouch - 0.6 * a * extend;
        }
        q[6] = q[8] = -0.6 * a * crouch + 2.0 * a * extend;
        q[7] = q[9] = 0.3 + 0.3 * crouch;
      }
      for (int d = 0; d < kWalkerDofs; ++d) {
        values[static_cast<size_t>(f) * kWalkerDofs + d] = static_cast<float>(q[d] + noise_(rng_));
      }
    }
    return core::BakedClip::FromFrames(30.0f, kWalkerDofs, {}, std::move(values)).value();
  }

  // `per_label` examples of each standard label, interleaved.
  std::vector<LabelledMotion> Set(int per_label) {
    std::vector<LabelledMotion> out;
    for (int k = 0; k < per_label; ++k) {
      for (std::string_view label : kStandardLabels) {
        LabelledMotion m;
        m.label = std::string(label);
        m.name = m.label + "_" + std::to_string(k);
        m.clip = Make(m.label);
        out.push_back(std::move(m));
      }
    }
    return out;
  }

 private:
  double Uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  int Int(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }

  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 0.02};
};

}  // namespace kinevo::learn::testing
