// Raw binary I/O of trivially copyable values and vectors, for checkpoints.
// The bytes are the machine's own: a checkpoint is read back by the same
// build on the same platform (what resuming a run needs), and is refused
// otherwise by the header check of its reader.
#pragma once

#include "polydem/core/error.hpp"

#include <cstdint>
#include <istream>
#include <ostream>
#include <type_traits>
#include <vector>

namespace polydem::binary {

template <class T>
void put(std::ostream& o, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  o.write(reinterpret_cast<const char*>(&v), sizeof v);
}

template <class T>
void put(std::ostream& o, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  put(o, static_cast<std::uint64_t>(v.size()));
  if (!v.empty()) o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}

template <class T>
void get(std::istream& in, T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (!in.read(reinterpret_cast<char*>(&v), sizeof v)) throw InvalidArgument("checkpoint: truncated data");
}

/// Reads a vector; refuses sizes above max_size (a corrupted length).
template <class T>
void get(std::istream& in, std::vector<T>& v, std::uint64_t max_size) {
  static_assert(std::is_trivially_copyable_v<T>);
  std::uint64_t n = 0;
  get(in, n);
  if (n > max_size) throw InvalidArgument("checkpoint: corrupted vector length " + std::to_string(n));
  v.resize(static_cast<std::size_t>(n));
  if (n && !in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T))))
    throw InvalidArgument("checkpoint: truncated data");
}

}  // namespace polydem::binary
