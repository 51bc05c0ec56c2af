// The rectification layer's limb filter (paper 002, "Rectification"): a
// Kalman filter with a constant-velocity model run forward over a channel's
// frames, then the Rauch-Tung-Striebel smoother run backward, so the result
// is the best estimate from every frame (it does not lag as a forward
// filter alone does).
//
// State x = (value, rate); x(f+1) = F x(f) + w, F = [1 dt; 0 1], w white
// acceleration noise of spectral density q: Q = q [dt^3/3 dt^2/2; dt^2/2 dt].
// Measurement z(f) = value + v, v of variance r. q / r sets how much is
// smoothed: in steady state the smoother is a low-pass whose corner is near
// (q / r)^(1/4) rad/s (the defaults: 45 rad/s, 7 Hz, so a walk's 1-3 Hz
// limb swing passes and frame-to-frame jitter is damped).
#pragma once

#include <span>

namespace kinevo::core::direct {

struct KalmanSettings {
  float dt = 1.0f / 30.0f;      // seconds between frames (> 0)
  float accel_noise = 400.0f;   // q, units^2 / s^3: how fast the true rate may change
  float measure_noise = 1e-4f;  // r, units^2: the variance of the jitter to remove
};

// Replaces `values` by the smoothed estimate, in place. Fewer than 2 values,
// or non-positive settings, leave it unchanged.
void SmoothConstantVelocity(std::span<float> values, const KalmanSettings& settings);

}  // namespace kinevo::core::direct
