// The C++ side of the Python tests and of the Python overhead bench: builds a
// scene file's System, runs it, and prints the state hash and the run's wall
// time, so that Python's results can be compared with the C++ API's bit for
// bit and its speed with C++'s in the same minute.
// Usage: python_reference SCENE STEPS [THREADS]
#include "polydem/scene/scene.hpp"
#include "polydem/scene/scene_file.hpp"
#include "polydem/simulation/state_hash.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  using namespace polydem;
  if (argc < 3) {
    std::fprintf(stderr, "usage: python_reference SCENE STEPS [THREADS]\n");
    return 2;
  }
  try {
    Scene scene = load_scene(argv[1]);
    if (argc > 3) scene.threads = std::stoi(argv[3]);
    System system = build_system(scene);
    const auto t0 = std::chrono::steady_clock::now();
    system.run(std::stoull(argv[2]));
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%016llx %.6f\n", static_cast<unsigned long long>(state_hash(system)), wall);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "python_reference: %s\n", e.what());
    return 2;
  }
  return 0;
}
