#include "core/project/sample_block.h"

#include <bit>
#include <cmath>
#include <cstring>

#include "core/base/base64.h"

namespace kinevo::core::project_format {
namespace {

constexpr std::string_view kSampledMagic = "KVS1";
constexpr std::string_view kKeyedMagic = "KVK1";

void PutU32(std::string& out, uint32_t v) {
  for (int b = 0; b < 4; ++b) out += static_cast<char>((v >> (8 * b)) & 0xFF);
}
void PutF32(std::string& out, float v) {
  PutU32(out, std::bit_cast<uint32_t>(v));
}

uint32_t GetU32(const uint8_t* p) {
  return uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24;
}
float GetF32(const uint8_t* p) {
  return std::bit_cast<float>(GetU32(p));
}

std::string Byte(size_t at) {
  return "byte " + std::to_string(at) + ": ";
}

}  // namespace

BlockKind BlockKindOf(const Curve& curve, float frame_rate) {
  const int n = curve.KeyCount();
  if (n < kMinBlockKeys) return BlockKind::kNone;
  const bool rate_ok = frame_rate > 0.0f && std::isfinite(frame_rate);
  const float start = curve.StartTime();
  if (curve.IsSampled()) {
    // Plain linear and finite by construction; sampled at the clip's rate
    // unless it was made at another one.
    if (curve.SampleRate() == frame_rate) return BlockKind::kSampled;
    bool sampled = rate_ok;
    for (int i = 0; i < n && sampled; ++i) {
      sampled = curve.KeyTime(i) == DenseKeyTime(start, frame_rate, i);
    }
    return sampled ? BlockKind::kSampled : BlockKind::kKeyed;
  }
  const std::vector<Key>& keys = curve.keys();
  bool sampled = rate_ok;
  for (size_t i = 0; i < keys.size(); ++i) {
    const Key& k = keys[i];
    if (k.interpolation != Interpolation::kLinear || k.easing != Easing{} ||
        k.left_type != HandleType::kAutoClamped || k.right_type != HandleType::kAutoClamped ||
        !std::isfinite(k.value) || !std::isfinite(k.time)) {
      return BlockKind::kNone;
    }
    sampled = sampled && k.time == DenseKeyTime(start, frame_rate, i);
  }
  return sampled ? BlockKind::kSampled : BlockKind::kKeyed;
}

std::string EncodeBlock(const Curve& curve, BlockKind kind) {
  // KeyTime / KeyValue read a sampled curve without building its keys.
  const int n = curve.KeyCount();
  std::string bytes;
  bytes.reserve(12 + 8 * static_cast<size_t>(n));
  bytes += kind == BlockKind::kSampled ? kSampledMagic : kKeyedMagic;
  PutU32(bytes, static_cast<uint32_t>(n));
  if (kind == BlockKind::kSampled) {
    PutF32(bytes, curve.StartTime());
    for (int i = 0; i < n; ++i) PutF32(bytes, curve.KeyValue(i));
  } else {
    for (int i = 0; i < n; ++i) {
      PutF32(bytes, curve.KeyTime(i));
      PutF32(bytes, curve.KeyValue(i));
    }
  }
  return EncodeBase64(bytes);
}

bool DecodeBlock(std::string_view base64, float frame_rate, size_t max_keys, Curve* curve,
                 size_t* key_count, std::string* problem) {
  *curve = Curve();
  *key_count = 0;
  if (base64.size() % 4 != 0) {
    *problem = "not valid base64 (its length, " + std::to_string(base64.size()) +
               ", is not a multiple of 4)";
    return false;
  }
  // The header (magic, count, start) is checked against the block's size,
  // known from the base64 length, before the block is decoded or any key
  // allocated: the first 12 base64 characters are the first 9 bytes.
  const size_t size = Base64DecodedSize(base64);
  std::vector<uint8_t> head;
  if (size < 8) {
    *problem =
        Byte(0) + "the block has " + std::to_string(size) + " bytes, fewer than its 8-byte header";
    return false;
  }
  if (!DecodeBase64(base64.substr(0, 12), &head) || head.size() < 8) {
    *problem = "not valid base64 (a character outside the alphabet, or misplaced '=')";
    return false;
  }
  const std::string_view magic(reinterpret_cast<const char*>(head.data()), 4);
  const bool sampled = magic == kSampledMagic;
  if (!sampled && magic != kKeyedMagic) {
    *problem = Byte(0) + "not a channel block (expected \"KVS1\" or \"KVK1\")";
    return false;
  }
  const size_t header = sampled ? 12 : 8;
  const size_t stride = sampled ? 4 : 8;
  const uint32_t count = GetU32(head.data() + 4);
  if (count > max_keys) {
    *problem = Byte(4) + "the header counts " + std::to_string(count) +
               " keys, more than the limit of " + std::to_string(max_keys);
    return false;
  }
  if (size < header || (size - header) % stride != 0 || (size - header) / stride != count) {
    const size_t held = size < header ? 0 : (size - header) / stride;
    *problem = Byte(4) + "the header counts " + std::to_string(count) +
               " keys but the block holds " + std::to_string(size < header ? 0 : size - header) +
               " bytes of keys (" + std::to_string(held) + " keys)" +
               (held < count ? "; the block is truncated" : "");
    return false;
  }
  if (sampled && !(frame_rate > 0.0f && std::isfinite(frame_rate))) {
    *problem = "a sampled block needs the clip's frame_rate to be a positive number";
    return false;
  }
  std::vector<uint8_t> bytes;
  if (!DecodeBase64(base64, &bytes)) {
    *problem = "not valid base64 (a character outside the alphabet, or misplaced '=')";
    return false;
  }
  const float start = sampled ? GetF32(bytes.data() + 8) : 0.0f;
  if (!std::isfinite(start)) {
    *problem = Byte(8) + "the start time is not a finite number";
    return false;
  }
  // A sampled block becomes a sampled curve (4 bytes a key in memory too);
  // keyed blocks become keys.
  std::vector<float> values;
  std::vector<Key> keys;
  (sampled ? values.reserve(count) : keys.reserve(count));
  float previous_time = 0.0f;
  for (size_t i = 0; i < count; ++i) {
    const size_t at = header + stride * i;
    const float time = sampled ? DenseKeyTime(start, frame_rate, i) : GetF32(bytes.data() + at);
    const float value = GetF32(bytes.data() + at + (sampled ? 0 : 4));
    const std::string place = Byte(at) + "key " + std::to_string(i) + ": ";
    if (!std::isfinite(value) || !std::isfinite(time)) {
      *problem = place + (sampled || std::isfinite(time) ? "the value" : "the time") +
                 " is not a finite number";
      return false;
    }
    if (i > 0 && !(time > previous_time)) {
      *problem =
          place + (sampled ? "falls at the same time as the key before it (the start and the "
                             "frame rate give no strictly increasing times)"
                           : "its time is not after the previous key's; keys must have strictly "
                             "increasing times");
      return false;
    }
    previous_time = time;
    if (sampled) {
      values.push_back(value);
    } else {
      keys.push_back(MakeKey(time, value, Interpolation::kLinear));
    }
  }
  *key_count = count;
  *curve = sampled ? Curve::Sampled(start, frame_rate, std::move(values)) : Curve(std::move(keys));
  return true;
}

}  // namespace kinevo::core::project_format
