// The one way Kinevo includes tinygltf 2.7: without image decoding, without
// its file-system code (ReadGltfSource hands it placeholder buffers through
// callbacks), and with the system nlohmann-json. The implementation is
// compiled once, in tiny_gltf_impl.cpp.
#pragma once

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_NO_FS
#include <tiny_gltf.h>
