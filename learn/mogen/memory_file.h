// The MoGen memory file: a trained generator (its settings, channels,
// ALL(t) as segments, attention, relation counts and recent frames) as JSON,
// so that `kinevo-cli mogen train` and the editor can hand it on, and the
// same generator continues bit for bit after a save and a load.
//
//   {"format": "kinevo-mogen-memory", "version": 2 (1 is still read),
//    "settings": {...GeneratorSettings members, "rule": "copy"...},
//    "channels": [{"name": "hips.tx", "tolerance": 0.001}, ...],
//    "steps": 1234, "recent": [[frame], ...], "driven": [0, 1, ...],
//    "state": [{"segments": [null | {"values": [...], "direction": 1,
//                                    "hits": 3, "starts": [...]}],
//               "open": {"start": s, "direction": d, "values": [...]},
//               "attention": [[t, v], ...], "selected": t, "offset": o,
//               "jumped": 0|1, "bends": n, "last_bend": t}, ...],
//    "relation": [[i, j, count], ...],
//    "groups": [{"time": t, "area": a, "continued": false, "channels": [...]}],
//    "replay": [[time, weight, distance], ...]}   (version 2)
//
// Reading goes through core::JsonCursor: every count is bounded before
// anything is allocated, and an error names the file and the JSON path
// ("walk_memory.json /state/3/segments/7/values: expected 2 to 33 values").
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "core/base/status.h"
#include "learn/mogen/generator.h"

namespace kinevo::learn::mogen {

// The memory as compact JSON text.
std::string MemoryToJson(const Generator& generator);
// Writes it atomically (core/base/atomic_file.h).
core::Status SaveMemory(const Generator& generator, const std::string& path);

// Reads a memory from text; `source` names it in messages.
core::Expected<std::unique_ptr<Generator>> MemoryFromJson(std::string_view text,
                                                          const std::string& source);
core::Expected<std::unique_ptr<Generator>> LoadMemory(const std::string& path);

// Bounds the reader enforces (also what a generator can be made with).
inline constexpr int kMaxChannels = 4096;

}  // namespace kinevo::learn::mogen
