// tinygltf's implementation, compiled exactly once for the whole program.
// tinygltf 2.7 with TINYGLTF_NO_FS still uses std::ofstream in its writer.
#include <fstream>

#define TINYGLTF_IMPLEMENTATION
#include "core/io/gltf/tiny_gltf_config.h"
