// libFuzzer targets for every file reader of the suite. A reader may accept
// an input or reject it with lm::Error; anything else — a crash, a hang, a
// sanitizer report, another exception — is a bug. Readers take paths, so
// each input is written to a file first. Build: scripts/fuzz.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "core/error.h"
#include "exr/exr_io.h"
#include "scene/scene_io.h"

namespace {

// One scratch file per process, named with the extension the reader dispatches on.
std::string scratch_file(const char* extension) {
  return "/tmp/lm-fuzz-" + std::to_string(::getpid()) + extension;
}

template <typename Read>
void read_bytes(const std::uint8_t* data, std::size_t size, const char* extension, Read read) {
  const std::string path = scratch_file(extension);
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  try {
    read(path);
  } catch (const lm::Error&) {
    // A clean rejection: the one-line error a tool would print.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
#if defined(LM_FUZZ_EXR)
  read_bytes(data, size, ".exr", [](const std::string& path) { lm::exr::read_exr(path); });
#elif defined(LM_FUZZ_GLTF)
  read_bytes(data, size, ".gltf", [](const std::string& path) { lm::scene::read_scene(path); });
#elif defined(LM_FUZZ_GLB)
  read_bytes(data, size, ".glb", [](const std::string& path) { lm::scene::read_scene(path); });
#elif defined(LM_FUZZ_OBJ)
  read_bytes(data, size, ".obj", [](const std::string& path) { lm::scene::read_scene(path); });
#elif defined(LM_FUZZ_PLY)
  read_bytes(data, size, ".ply", [](const std::string& path) { lm::scene::read_scene(path); });
#elif defined(LM_FUZZ_OFF)
  read_bytes(data, size, ".off", [](const std::string& path) { lm::scene::read_scene(path); });
#endif
  return 0;
}
