// Standard base64 (RFC 4648, '+' '/' alphabet, '=' padding, no line breaks):
// the binary payloads of text formats — glTF data URIs and the dense sample
// blocks of project files.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace kinevo::core {

// The base64 text of `bytes`, padded to a multiple of 4 characters.
std::string EncodeBase64(std::string_view bytes);
// The number of bytes `payload` decodes to when it is valid base64 (its
// length a multiple of 4); computed without decoding, so callers can bound
// a size before allocating.
size_t Base64DecodedSize(std::string_view payload);
// Decodes standard base64 (with '=' padding, no whitespace); false on any
// character outside the alphabet or a bad length.
bool DecodeBase64(std::string_view in, std::vector<uint8_t>* out);

}  // namespace kinevo::core
