// The first, defensive stage of glTF import: everything that must be checked
// before tinygltf 2.7 sees a byte. It
//   - unpacks the GLB container (header, chunk lengths, alignment),
//   - bounds the JSON's size and nesting depth, then parses it with nlohmann,
//   - checks asset.version, and every buffer's byteLength against its data:
//     a data URI's decoded size, the BIN chunk, or the external file's size
//     (tinygltf issue #416 allocates ~8 EiB for a short data URI otherwise),
//   - refuses URIs that are not well formed, leave the asset's folder (..,
//     absolute paths) or name a directory (tinygltf issue #373),
//   - loads the buffers itself, within fixed limits,
//   - and writes the JSON that tinygltf will parse: only the parts Kinevo reads
//     (nodes, skins, animations, accessors, buffer views), with buffers
//     replaced by placeholders and extras/extensions removed, so tinygltf
//     never touches the file system, decodes data, or recurses into free-form
//     JSON.
// Every message names the file and the JSON path ("Fox.gltf /buffers/0/uri:
// ...").
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/base/base64.h"  // DecodeBase64, which data URIs use
#include "core/base/status.h"

namespace kinevo::core {

// Fixed limits on what one import may allocate or process.
struct GltfLimits {
  size_t max_file_bytes = size_t{512} << 20;    // the .gltf/.glb file itself
  size_t max_json_bytes = size_t{64} << 20;     // the JSON text
  size_t max_buffer_bytes = size_t{512} << 20;  // all buffers together
  int max_json_depth = 64;                      // nesting of arrays and objects
  size_t max_array_elements = size_t{1} << 20;  // nodes, accessors, ... each
  size_t max_accessor_elements = size_t{1} << 24;
  size_t max_samples = size_t{1} << 26;  // frames x joints evaluated per animation
};

struct GltfSource {
  std::string name;      // the file name, for messages
  std::string base_dir;  // folder of external resources; empty: none may be read
  bool glb = false;
  nlohmann::json doc;  // the whole parsed JSON (extras included)
  // Buffer i's bytes. available[i] is false when the buffer lives somewhere
  // Kinevo does not read (an http URI, or any file for in-memory input); the
  // reason is in unavailable_reason[i], and reading an accessor from it fails.
  std::vector<std::vector<uint8_t>> buffers;
  std::vector<char> available;
  std::vector<std::string> unavailable_reason;
  // Accessors that may be carried but not read (an unknown type), by index,
  // with the message to give when something reads one.
  std::map<size_t, std::string> unusable_accessors;
  std::string tinygltf_json;  // the sanitised JSON for tinygltf (see above)
  std::vector<std::string> warnings;
};

// `bytes` is the whole file; `name` prefixes messages; external buffers are
// resolved in `base_dir` (empty: in-memory input, external buffers are
// unavailable).
Expected<GltfSource> ReadGltfSource(std::string_view bytes, const std::string& name,
                                    const std::string& base_dir, const GltfLimits& limits);

// Percent-decodes a URI reference; nullopt-like failure returns false and
// leaves `out` unspecified.
bool PercentDecode(std::string_view in, std::string* out);

}  // namespace kinevo::core
