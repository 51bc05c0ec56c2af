// Private to core/command: the checks every command makes when applied, and
// the message pieces they share, so that "clip 3 does not exist (the project
// has 2 clips)" reads the same from every command.
#pragma once

#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/base/status.h"
#include "core/project/project.h"

namespace kinevo::core::command_detail {

// A number as messages show it ("0.5", not "0.500000").
std::string Num(float v);
// "1 clip", "2 clips".
std::string Count(size_t n, const char* noun);

bool Finite(float v);
bool Finite(const glm::vec2& v);
bool Finite(const glm::vec3& v);
bool FiniteKey(const Key& k);

// Each fails naming what does not exist and how many there are.
Status CheckClip(const Project& p, int clip);
Status CheckChannel(const Project& p, int clip, int channel);
Status CheckKey(const Project& p, int clip, int channel, int key);
Status CheckTrack(const Project& p, int track);
Status CheckStrip(const Project& p, int track, int strip);
// A strip about to enter the timeline: valid numbers and an existing clip.
Status CheckNewStrip(const Project& p, const ClipStrip& strip);
// The clip-level numbers by the clip module's own rules (positive duration and
// rate, a sane frame count), checked on a channel-less copy.
Status CheckClipNumbers(const std::string& name, float duration, float frame_rate);
// A track weight in [0, 1].
Status CheckWeight(float weight);
// Finite keys in strictly increasing time.
Status CheckCurve(const Curve& curve);

// Position at which a strip starting at `start` is inserted so the track
// stays sorted by start (after strips with the same start).
int SortedInsertIndex(const std::vector<ClipStrip>& strips, float start);

// "<action>: <why>", the form of every command's failure.
Status Failed(const char* action, const Status& why);

}  // namespace kinevo::core::command_detail
