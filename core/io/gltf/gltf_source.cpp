#include "core/io/gltf/gltf_source.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>

namespace kinevo::core {
namespace {

using Json = nlohmann::json;

constexpr uint32_t kGlbMagic = 0x46546C67u;  // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534Au;
constexpr uint32_t kChunkBin = 0x004E4942u;

uint32_t U32(std::string_view b, size_t at) {
  return static_cast<uint32_t>(static_cast<uint8_t>(b[at])) |
         (static_cast<uint32_t>(static_cast<uint8_t>(b[at + 1])) << 8) |
         (static_cast<uint32_t>(static_cast<uint8_t>(b[at + 2])) << 16) |
         (static_cast<uint32_t>(static_cast<uint8_t>(b[at + 3])) << 24);
}

class Errors {
 public:
  explicit Errors(const std::string& name) : name_(name) {}
  Status At(const std::string& path, const std::string& what) const {
    return Status::Error(name_ + " " + (path.empty() ? "/" : path) + ": " + what);
  }
  Status File(const std::string& what) const { return Status::Error(name_ + ": " + what); }

 private:
  const std::string& name_;
};

// Deepest nesting of [ and { outside strings; stops counting once past limit.
int JsonDepth(std::string_view text, int limit) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > limit) return deepest;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

bool IsIntegral(const Json& v) {
  if (v.is_number_integer()) return true;
  if (!v.is_number_float()) return false;
  const double d = v.get<double>();
  return std::isfinite(d) && d == std::floor(d) && std::abs(d) < 9.0e15;
}

int64_t AsInt(const Json& v) {
  return v.is_number_float() ? static_cast<int64_t>(v.get<double>()) : v.get<int64_t>();
}

// tinygltf reads integer properties only from JSON integers; the spec allows
// any number with an integral value (the validator's integer_written_as_float).
void NormaliseIntegers(Json* v) {
  if (v->is_object() || v->is_array()) {
    for (Json& child : *v) NormaliseIntegers(&child);
  } else if (v->is_number_float() && IsIntegral(*v)) {
    *v = static_cast<int64_t>(v->get<double>());
  }
}

void StripFreeForm(Json* v) {
  if (v->is_object()) {
    v->erase("extras");
    v->erase("extensions");
    for (Json& child : *v) StripFreeForm(&child);
  } else if (v->is_array()) {
    for (Json& child : *v) StripFreeForm(&child);
  }
}

bool HasScheme(std::string_view uri) {
  // RFC 3986: scheme = ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":"
  if (uri.empty() || !std::isalpha(static_cast<unsigned char>(uri[0]))) return false;
  for (size_t i = 1; i < uri.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(uri[i]);
    if (c == ':') return true;
    if (!std::isalnum(c) && c != '+' && c != '-' && c != '.') return false;
  }
  return false;
}

struct DataUri {
  std::string mime;
  bool base64 = false;  // else the payload is percent-encoded bytes (RFC 2397)
  std::string_view payload;
};

bool ParseDataUri(std::string_view uri, DataUri* out) {
  if (uri.substr(0, 5) != "data:") return false;
  const size_t comma = uri.find(',');
  if (comma == std::string_view::npos) return false;
  std::string_view header = uri.substr(5, comma - 5);
  constexpr std::string_view kBase64 = ";base64";
  out->base64 =
      header.size() >= kBase64.size() && header.substr(header.size() - kBase64.size()) == kBase64;
  out->mime = std::string(out->base64 ? header.substr(0, header.size() - kBase64.size()) : header);
  out->payload = uri.substr(comma + 1);
  return true;
}

// Checks a relative URI reference for a local file: decodable, relative, and
// staying inside the asset's folder. Fills the decoded relative path.
Status CheckRelativeUri(const std::string& uri, const std::string& path, const Errors& err,
                        std::string* decoded) {
  if (!PercentDecode(uri, decoded))
    return err.At(path, "'" + uri + "' is not a valid URI (bad percent-encoding)");
  if (decoded->empty()) return err.At(path, "empty URI");
  if (decoded->find('\0') != std::string::npos) return err.At(path, "URI contains a NUL character");
  if ((*decoded)[0] == '/' || (*decoded)[0] == '\\') {
    return err.At(
        path,
        "'" + uri + "' is an absolute path; Kinevo reads only files inside the asset's folder");
  }
  size_t start = 0;
  while (start <= decoded->size()) {
    size_t end = decoded->find_first_of("/\\", start);
    if (end == std::string::npos) end = decoded->size();
    if (decoded->compare(start, end - start, "..") == 0) {
      return err.At(
          path, "'" + uri + "' leaves the asset's folder (..); Kinevo reads only files inside it");
    }
    start = end + 1;
  }
  if (decoded->back() == '/' || decoded->back() == '\\')
    return err.At(path, "'" + uri + "' names a directory");
  return Status::Ok();
}

Status LoadExternal(const std::string& base_dir, const std::string& rel, const std::string& uri,
                    uint64_t byte_length, const std::string& path, const Errors& err,
                    std::vector<uint8_t>* out, std::vector<std::string>* warnings) {
  const std::string full = base_dir.empty() ? rel : base_dir + "/" + rel;
  struct stat st {};
  if (::stat(full.c_str(), &st) != 0)
    return err.At(path, "file '" + uri + "' not found beside the asset");
  if (S_ISDIR(st.st_mode)) return err.At(path, "'" + uri + "' names a directory, not a file");
  if (!S_ISREG(st.st_mode)) return err.At(path, "'" + uri + "' is not a regular file");
  const uint64_t size = static_cast<uint64_t>(st.st_size);
  if (size < byte_length) {
    return err.At(path, "'" + uri + "' has " + std::to_string(size) +
                            " bytes but byteLength says " + std::to_string(byte_length));
  }
  if (size > byte_length) {
    warnings->push_back(err.At(path, "'" + uri + "' has " + std::to_string(size) +
                                         " bytes, more than byteLength " +
                                         std::to_string(byte_length) + "; the rest is ignored")
                            .message());
  }
  std::ifstream in(full, std::ios::binary);
  if (!in) return err.At(path, "cannot open '" + uri + "'");
  out->resize(byte_length);
  in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(byte_length));
  if (static_cast<uint64_t>(in.gcount()) != byte_length)
    return err.At(path, "cannot read '" + uri + "'");
  return Status::Ok();
}

Status CheckArrayOfObjects(const Json& doc, const char* key, const GltfLimits& limits,
                           const Errors& err) {
  auto it = doc.find(key);
  if (it == doc.end()) return Status::Ok();
  const std::string path = std::string("/") + key;
  if (!it->is_array()) return err.At(path, "expected an array");
  if (it->size() > limits.max_array_elements) {
    return err.At(path, std::to_string(it->size()) + " entries exceed the limit of " +
                            std::to_string(limits.max_array_elements));
  }
  for (size_t i = 0; i < it->size(); ++i) {
    if (!(*it)[i].is_object()) return err.At(path + "/" + std::to_string(i), "expected an object");
  }
  return Status::Ok();
}

}  // namespace

bool PercentDecode(std::string_view in, std::string* out) {
  out->clear();
  out->reserve(in.size());
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (size_t i = 0; i < in.size(); ++i) {
    if (in[i] != '%') {
      out->push_back(in[i]);
      continue;
    }
    if (i + 2 >= in.size()) return false;
    const int hi = hex(in[i + 1]);
    const int lo = hex(in[i + 2]);
    if (hi < 0 || lo < 0) return false;
    out->push_back(static_cast<char>(hi * 16 + lo));
    i += 2;
  }
  return true;
}

Expected<GltfSource> ReadGltfSource(std::string_view bytes, const std::string& name,
                                    const std::string& base_dir, const GltfLimits& limits) {
  const Errors err(name);
  GltfSource src;
  src.name = name;
  src.base_dir = base_dir;
  if (bytes.size() > limits.max_file_bytes) {
    return err.File("file has " + std::to_string(bytes.size()) + " bytes, more than the limit of " +
                    std::to_string(limits.max_file_bytes));
  }
  if (bytes.empty()) return err.File("the file is empty");

  // --- GLB container.
  std::string_view json_text = bytes;
  std::string_view bin_chunk;
  bool has_bin = false;
  if (bytes.size() >= 4 && U32(bytes, 0) == kGlbMagic) {
    src.glb = true;
    if (bytes.size() < 12)
      return err.File("GLB header is truncated (" + std::to_string(bytes.size()) + " of 12 bytes)");
    const uint32_t version = U32(bytes, 4);
    if (version != 2)
      return err.File("GLB version " + std::to_string(version) + " is not supported (only 2)");
    const uint32_t length = U32(bytes, 8);
    if (length > bytes.size() || length < 12) {
      return err.File("GLB header says " + std::to_string(length) + " bytes but the file has " +
                      std::to_string(bytes.size()));
    }
    if (length < bytes.size()) {
      src.warnings.push_back(
          err.File(std::to_string(bytes.size() - length) + " bytes after the GLB's end are ignored")
              .message());
      bytes = bytes.substr(0, length);
    }
    size_t at = 12;
    int chunk = 0;
    bool has_json = false;
    while (at < bytes.size()) {
      if (bytes.size() - at < 8)
        return err.File("GLB chunk " + std::to_string(chunk) + " header is truncated");
      const uint32_t chunk_length = U32(bytes, at);
      const uint32_t chunk_type = U32(bytes, at + 4);
      if (chunk_length > bytes.size() - at - 8) {
        return err.File("GLB chunk " + std::to_string(chunk) + " claims " +
                        std::to_string(chunk_length) + " bytes, more than the file holds");
      }
      const std::string_view data = bytes.substr(at + 8, chunk_length);
      if (chunk == 0) {
        if (chunk_type != kChunkJson) return err.File("GLB's first chunk is not JSON");
        json_text = data;
        has_json = true;
      } else if (chunk_type == kChunkJson) {
        return err.File("GLB has a second JSON chunk (chunk " + std::to_string(chunk) + ")");
      } else if (chunk_type == kChunkBin) {
        if (has_bin)
          return err.File("GLB has a second BIN chunk (chunk " + std::to_string(chunk) + ")");
        if (chunk != 1) return err.File("GLB's BIN chunk must directly follow the JSON chunk");
        bin_chunk = data;
        has_bin = true;
      }  // Unknown chunk types are skipped, as the spec requires.
      at += 8 + static_cast<size_t>(chunk_length);
      // Chunks are 4-byte aligned; a short tail of padding is tolerated.
      while (at % 4 != 0 && at < bytes.size()) ++at;
      ++chunk;
    }
    if (!has_json) return err.File("GLB has no JSON chunk");
  }

  // --- JSON.
  if (json_text.size() > limits.max_json_bytes) {
    return err.File("JSON has " + std::to_string(json_text.size()) +
                    " bytes, more than the limit of " + std::to_string(limits.max_json_bytes));
  }
  if (json_text.size() >= 3 && static_cast<uint8_t>(json_text[0]) == 0xEF &&
      static_cast<uint8_t>(json_text[1]) == 0xBB && static_cast<uint8_t>(json_text[2]) == 0xBF) {
    return err.File("JSON starts with a byte order mark, which glTF forbids");
  }
  if (JsonDepth(json_text, limits.max_json_depth) > limits.max_json_depth) {
    return err.File("JSON nests deeper than " + std::to_string(limits.max_json_depth) + " levels");
  }
  try {
    src.doc = Json::parse(json_text.begin(), json_text.end());
  } catch (const Json::parse_error& e) {
    return err.File("invalid JSON at byte " + std::to_string(e.byte) + ": " + e.what());
  } catch (const std::exception& e) {
    return err.File(std::string("invalid JSON: ") + e.what());
  }
  const Json& doc = src.doc;
  if (!doc.is_object()) return err.At("", "the JSON root must be an object");

  // --- asset.
  auto asset = doc.find("asset");
  if (asset == doc.end() || !asset->is_object())
    return err.At("/asset", "missing; every glTF file must have one");
  auto version = asset->find("version");
  if (version == asset->end() || !version->is_string())
    return err.At("/asset/version", "missing or not a string");
  {
    const std::string v = version->get<std::string>();
    const size_t dot = v.find('.');
    bool well_formed = dot != std::string::npos && dot > 0 && dot + 1 < v.size();
    for (size_t i = 0; well_formed && i < v.size(); ++i) {
      if (i != dot && !std::isdigit(static_cast<unsigned char>(v[i]))) well_formed = false;
    }
    if (!well_formed) return err.At("/asset/version", "'" + v + "' is not a version like \"2.0\"");
    if (v.substr(0, dot) != "2")
      return err.At("/asset/version", "glTF " + v + " is not supported; Kinevo reads glTF 2.x");
  }
  if (auto mv = asset->find("minVersion"); mv != asset->end()) {
    if (!mv->is_string()) return err.At("/asset/minVersion", "expected a string");
    const std::string v = mv->get<std::string>();
    if (v.rfind("2.", 0) != 0)
      return err.At("/asset/minVersion", "requires glTF " + v + "; Kinevo reads glTF 2.x");
    if (v != "2.0") {
      src.warnings.push_back(
          err.At("/asset/minVersion", "requires glTF " + v + "; Kinevo reads it as 2.0").message());
    }
  }
  for (const char* key : {"nodes", "skins", "animations", "accessors", "bufferViews", "buffers",
                          "images", "scenes"}) {
    if (Status s = CheckArrayOfObjects(doc, key, limits, err); !s.ok()) return s;
  }

  // --- buffers.
  uint64_t total = 0;
  if (auto buffers = doc.find("buffers"); buffers != doc.end()) {
    const size_t n = buffers->size();
    src.buffers.resize(n);
    src.available.assign(n, 1);
    src.unavailable_reason.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const Json& b = (*buffers)[i];
      const std::string path = "/buffers/" + std::to_string(i);
      auto bl = b.find("byteLength");
      if (bl == b.end()) return err.At(path + "/byteLength", "missing");
      if (!IsIntegral(*bl) || AsInt(*bl) < 1)
        return err.At(path + "/byteLength", "must be an integer >= 1");
      const uint64_t byte_length = static_cast<uint64_t>(AsInt(*bl));
      if (byte_length > limits.max_buffer_bytes || total + byte_length > limits.max_buffer_bytes) {
        return err.At(path + "/byteLength",
                      std::to_string(byte_length) + " bytes exceed the limit of " +
                          std::to_string(limits.max_buffer_bytes) + " for all buffers");
      }
      total += byte_length;
      auto uri_it = b.find("uri");
      if (uri_it == b.end()) {
        if (!src.glb || i != 0) {
          // Legal (a placeholder); only reading from it is an error.
          src.available[i] = 0;
          src.unavailable_reason[i] = err.At(path,
                                             "has no uri, so its data is not in the file (only a "
                                             "GLB's first buffer uses the BIN chunk)")
                                          .message();
          continue;
        }
        if (!has_bin) return err.At(path, "refers to the GLB's BIN chunk, but the file has none");
        if (byte_length > bin_chunk.size()) {
          return err.At(path + "/byteLength", std::to_string(byte_length) +
                                                  " bytes, but the BIN chunk holds only " +
                                                  std::to_string(bin_chunk.size()));
        }
        src.buffers[i].assign(bin_chunk.begin(),
                              bin_chunk.begin() + static_cast<ptrdiff_t>(byte_length));
        continue;
      }
      if (!uri_it->is_string()) return err.At(path + "/uri", "expected a string");
      const std::string uri = uri_it->get<std::string>();
      DataUri data;
      if (uri.rfind("data:", 0) == 0) {
        if (!ParseDataUri(uri, &data))
          return err.At(path + "/uri", "malformed data URI (expected data:MIME[;base64],...)");
        if (data.mime != "application/octet-stream" && data.mime != "application/gltf-buffer") {
          return err.At(
              path + "/uri",
              "data URI has MIME type '" + data.mime +
                  "'; a buffer must be application/octet-stream or application/gltf-buffer");
        }
        if (!data.base64) {
          std::string bytes_out;
          if (data.payload.size() > 3 * byte_length + 3 ||
              !PercentDecode(data.payload, &bytes_out)) {
            return err.At(path + "/uri", "data URI is not valid percent-encoded data");
          }
          if (bytes_out.size() != byte_length) {
            return err.At(path + "/byteLength", std::to_string(byte_length) +
                                                    " bytes declared, but the data URI holds " +
                                                    std::to_string(bytes_out.size()));
          }
          src.buffers[i].assign(bytes_out.begin(), bytes_out.end());
          continue;
        }
        // Check the size before decoding anything (tinygltf issue #416).
        const size_t decoded = Base64DecodedSize(data.payload);
        if (data.payload.size() % 4 != 0 || decoded != byte_length) {
          return err.At(path + "/byteLength", std::to_string(byte_length) +
                                                  " bytes declared, but the data URI holds " +
                                                  std::to_string(decoded));
        }
        if (!DecodeBase64(data.payload, &src.buffers[i]))
          return err.At(path + "/uri", "data URI is not valid base64");
        continue;
      }
      if (HasScheme(uri)) {
        src.available[i] = 0;
        src.unavailable_reason[i] =
            err.At(path + "/uri", "'" + uri +
                                      "' is not a local file; Kinevo reads only files "
                                      "beside the asset")
                .message();
        src.warnings.push_back(src.unavailable_reason[i]);
        continue;
      }
      std::string rel;
      if (Status s = CheckRelativeUri(uri, path + "/uri", err, &rel); !s.ok()) return s;
      if (base_dir.empty()) {
        src.available[i] = 0;
        src.unavailable_reason[i] =
            err.At(path + "/uri", "external file '" + uri + "' cannot be read from memory")
                .message();
        continue;
      }
      if (Status s = LoadExternal(base_dir, rel, uri, byte_length, path + "/uri", err,
                                  &src.buffers[i], &src.warnings);
          !s.ok()) {
        return s;
      }
    }
  }
  if (src.glb && has_bin && (src.buffers.empty() || doc.at("buffers").at(0).contains("uri"))) {
    src.warnings.push_back(err.File("the GLB's BIN chunk is not used by any buffer").message());
  }

  // --- buffer views and accessors: types and ranges, before tinygltf reads
  // them (it checks few of them, and without JSON paths).
  auto int_field = [&](const Json& o, const char* key, const std::string& path, int64_t min,
                       int64_t max, bool required, int64_t* out) -> Status {
    auto it = o.find(key);
    if (it == o.end()) {
      if (required) return err.At(path + "/" + key, "missing");
      return Status::Ok();
    }
    if (!IsIntegral(*it) || AsInt(*it) < min || AsInt(*it) > max) {
      return err.At(path + "/" + key, "expected an integer in [" + std::to_string(min) + ", " +
                                          std::to_string(max) + "]");
    }
    *out = AsInt(*it);
    return Status::Ok();
  };
  const int64_t buffer_count =
      doc.contains("buffers") ? static_cast<int64_t>(doc.at("buffers").size()) : 0;
  int64_t view_count = 0;
  if (auto views = doc.find("bufferViews"); views != doc.end()) {
    view_count = static_cast<int64_t>(views->size());
    for (size_t i = 0; i < views->size(); ++i) {
      const Json& v = (*views)[i];
      const std::string path = "/bufferViews/" + std::to_string(i);
      int64_t buffer = -1, offset = 0, length = 0, stride = 0;
      if (buffer_count == 0) return err.At(path + "/buffer", "the file has no buffers");
      if (Status s = int_field(v, "buffer", path, 0, buffer_count - 1, true, &buffer); !s.ok())
        return s;
      if (Status s = int_field(v, "byteOffset", path, 0, int64_t{1} << 40, false, &offset); !s.ok())
        return s;
      if (Status s = int_field(v, "byteLength", path, 1, int64_t{1} << 40, true, &length); !s.ok())
        return s;
      if (Status s = int_field(v, "byteStride", path, 4, 252, false, &stride); !s.ok()) return s;
      const int64_t size = AsInt(doc.at("buffers").at(buffer).at("byteLength"));
      if (offset + length > size) {
        return err.At(path, "bytes " + std::to_string(offset) + ".." +
                                std::to_string(offset + length) + " lie outside buffer " +
                                std::to_string(buffer) + " (" + std::to_string(size) + " bytes)");
      }
    }
  }
  if (auto accessors = doc.find("accessors"); accessors != doc.end()) {
    for (size_t i = 0; i < accessors->size(); ++i) {
      const Json& a = (*accessors)[i];
      const std::string path = "/accessors/" + std::to_string(i);
      int64_t view = -1, offset = 0, component = 0, count = 0;
      if (a.contains("bufferView")) {
        if (view_count == 0) return err.At(path + "/bufferView", "the file has no buffer views");
        if (Status s = int_field(a, "bufferView", path, 0, view_count - 1, true, &view); !s.ok())
          return s;
      }
      if (Status s = int_field(a, "byteOffset", path, 0, int64_t{1} << 40, false, &offset); !s.ok())
        return s;
      if (Status s = int_field(a, "componentType", path, 5120, 5126, true, &component); !s.ok())
        return s;
      if (component == 5124)
        return err.At(path + "/componentType", "5124 (signed int) is not allowed in glTF 2.0");
      if (Status s = int_field(a, "count", path, 1, int64_t{1} << 40, true, &count); !s.ok())
        return s;
      auto type = a.find("type");
      static const char* kTypes[] = {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"};
      if (type == a.end() || !type->is_string())
        return err.At(path + "/type", "missing or not a string");
      if (std::none_of(std::begin(kTypes), std::end(kTypes),
                       [&](const char* t) { return *type == t; })) {
        // Unknown types are legal to carry (the validator warns); only reading one fails.
        src.unusable_accessors.emplace(
            i, err.At(path + "/type", "'" + type->get<std::string>() +
                                          "' is not SCALAR, VEC2, VEC3, VEC4, MAT2, MAT3 or MAT4")
                   .message());
      }
    }
  }

  // --- images: only the URIs are checked; Kinevo reads no image data.
  if (auto images = doc.find("images"); images != doc.end()) {
    for (size_t i = 0; i < images->size(); ++i) {
      const Json& img = (*images)[i];
      auto uri_it = img.find("uri");
      if (uri_it == img.end()) continue;
      const std::string path = "/images/" + std::to_string(i) + "/uri";
      if (!uri_it->is_string()) return err.At(path, "expected a string");
      const std::string uri = uri_it->get<std::string>();
      if (uri.rfind("data:", 0) == 0) {
        DataUri data;
        if (!ParseDataUri(uri, &data) || (data.base64 && data.payload.size() % 4 != 0)) {
          return err.At(path, "malformed data URI");
        }
        continue;
      }
      if (HasScheme(uri)) continue;
      std::string rel;
      if (Status s = CheckRelativeUri(uri, path, err, &rel); !s.ok()) return s;
    }
  }

  // --- the JSON tinygltf parses.
  Json t = Json::object();
  for (const char* key :
       {"asset", "nodes", "skins", "animations", "accessors", "bufferViews", "scenes", "scene"}) {
    if (auto it = doc.find(key); it != doc.end()) t[key] = *it;
  }
  if (t.contains("asset")) t["asset"] = {{"version", "2.0"}};
  for (const auto& [index, reason] : src.unusable_accessors)
    t["accessors"][index]["type"] = "SCALAR";
  Json placeholders = Json::array();
  for (size_t i = 0; i < src.buffers.size(); ++i) {
    placeholders.push_back(
        {{"byteLength", 1}, {"uri", "kinevo-buffer-" + std::to_string(i) + ".bin"}});
  }
  if (!placeholders.empty()) t["buffers"] = std::move(placeholders);
  StripFreeForm(&t);
  NormaliseIntegers(&t);
  src.tinygltf_json = t.dump();
  return src;
}

}  // namespace kinevo::core
