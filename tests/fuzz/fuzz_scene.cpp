// libFuzzer target: the scene parser on arbitrary text. It must either
// return a scene that validates or throw InvalidArgument; any other
// exception, crash, sanitizer report or hang is a bug.
#include "polydem/core/error.hpp"
#include "polydem/scene/scene_file.hpp"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const polydem::Scene s = polydem::parse_scene(text, "fuzz.toml");
    polydem::validate(s);  // what parse returned must be valid
    // And its TOML must read back to itself.
    const std::string again = polydem::to_toml(s);
    if (polydem::to_toml(polydem::parse_scene(again, "again.toml")) != again) __builtin_trap();
  } catch (const polydem::InvalidArgument&) {
  }
  return 0;
}
