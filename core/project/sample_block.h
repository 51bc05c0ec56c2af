// Private to core/project: the binary form of captured channels in a project
// file (format version 2, docs/FILE_FORMAT.md "Binary channels").
//
// A capture (BVH, a retargeted or recorded clip) has a linear key per frame,
// or per kept frame after key reduction. Written as key objects that is ~240
// bytes of JSON per key and a JSON DOM node per field when read back (the
// 2,752-frame CMU jump made a 64 MB file that took 4 s and 0.5 GB to load).
// A channel whose keys are all plain linear keys (default easing,
// auto-clamped handles, finite) is instead written as one base64 string, its
// "block", which the reader turns back into exactly the same keys:
//
//   "KVS1" sampled: u32 count, f32 start, then count f32 values; key i is at
//          DenseKeyTime(start, clip frame rate, i). 4 bytes a key.
//   "KVK1" keyed:   u32 count, then count (f32 time, f32 value) pairs, times
//          strictly increasing. 8 bytes a key (reduced captures, retargeted
//          clips whose still stretches were dropped).
//
// Every number is little-endian; base64 adds a third.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/curve/curve.h"

namespace kinevo::core::project_format {

// Below this a channel is written key by key: a block saves nothing on a
// handful of keys and the file stays readable by eye.
inline constexpr int kMinBlockKeys = 16;

// The time of sample i of a channel whose first key is at `start`, sampled at
// `frame_rate` (> 0): computed in double and rounded once, as the importers
// and Bake compute frame times (f / rate), so their keys qualify exactly.
inline float DenseKeyTime(float start, float frame_rate, size_t i) {
  return static_cast<float>(static_cast<double>(start) +
                            static_cast<double>(i) / static_cast<double>(frame_rate));
}

enum class BlockKind { kNone, kSampled, kKeyed };

// How the curve is written: kNone (key objects) unless it has at least
// kMinBlockKeys keys, all linear with the default easing, auto-clamped
// handles and finite values; then kSampled when key i is exactly at
// DenseKeyTime(first time, frame_rate, i), else kKeyed.
BlockKind BlockKindOf(const Curve& curve, float frame_rate);

// The curve's block in base64 (kind != kNone).
std::string EncodeBlock(const Curve& curve, BlockKind kind);

// The curve a block holds: sampled form for "KVS1" (Curve::Sampled), plain
// linear keys for "KVK1"; `key_count` is the number of keys the block holds
// (the curve merges any closer than 1e-6 s). At most `max_keys`; the size is checked against the
// header before anything is allocated. On failure returns false and sets
// `problem` to a message naming the byte offset in the decoded block ("byte
// 4: the header counts 2752 keys but the block holds 1000").
bool DecodeBlock(std::string_view base64, float frame_rate, size_t max_keys, Curve* curve,
                 size_t* key_count, std::string* problem);

}  // namespace kinevo::core::project_format
