// Scene files: TOML (parsed by toml11) into a Scene, strictly. An unknown
// key, a wrong type or a value out of range is an error naming the file, the
// line, the key and what is allowed; nothing is guessed. The format is
// documented in data/scenes/README.md; every key is optional and defaults
// to the Scene's default.
//
// This is the library target polydem::scene (it adds the toml11 dependency
// to polydem::polydem, which stays free of it).
#pragma once

#include "polydem/scene/scene.hpp"

#include <string>

namespace polydem {

/// Parses a scene file. Throws InvalidArgument ("FILE:LINE: message").
Scene load_scene(const std::string& path);

/// Parses scene text; `origin` names it in messages.
Scene parse_scene(const std::string& text, const std::string& origin);

/// The scene as TOML text that parse_scene reads back to the same Scene.
std::string to_toml(const Scene& scene);

}  // namespace polydem
