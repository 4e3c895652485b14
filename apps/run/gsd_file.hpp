// GsdWriter: writes files in GSD, the General Simulation Data format of
// HOOMD-blue (file layer version 2.0), which OVITO, HOOMD-blue, freud and
// the gsd Python package read. Written from the format's specification
// (gsd.readthedocs.io, "File layer"), not from its library:
//
//   a 256-byte header (magic 0x65DF65DF65DF65DF, the format and schema
//   versions, the application and schema names, where the index and the
//   name list are and how large they are), a name list (the chunk names,
//   0-terminated, in 64-byte segments), an index of 32-byte entries (frame,
//   N, location, M, name id, type, flags; sorted by frame, then name id;
//   the first entry at location 0 ends it) and the chunks' data.
//
// Frames are appended one at a time: a frame's chunks go to the end of the
// file, then their index entries into the index's free room; a full index
// is rewritten, twice as large, after the data and the header then points
// at it. A frame is in the file once its index entries are. mark() is the
// file's state after the last whole frame; reopen() cuts a file back to a
// mark (a run resumed from its checkpoint continues the file it had then,
// and ends with the same bytes as a run that was never stopped).
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <type_traits>
#include <string>
#include <vector>

namespace polydem::run {

/// The chunk types of the GSD file layer (their codes).
enum class GsdType : std::uint8_t { uint8 = 1, uint16, uint32, uint64, int8, int16, int32, int64, float32, float64, character };

/// A GSD file's state after a whole frame (GsdWriter::mark()).
struct GsdMark {
  std::uint64_t file_size = 0, frames = 0, entries = 0, index_location = 0, index_capacity = 0;
};

/// Appends frames to a GSD file (above).
class GsdWriter {
 public:
  /// Creates `path` (replacing a file there) for chunks named `names` (every
  /// name a frame may hold; at most 65535), written by `application` in
  /// `schema` at `schema_version` (major, minor). Throws std::runtime_error
  /// when it cannot write.
  static GsdWriter create(const std::filesystem::path& path, const std::vector<std::string>& names,
                          const std::string& application, const std::string& schema, int schema_major, int schema_minor);
  /// Reopens a file this writer made for the same names, cut back to `mark`.
  /// Throws std::runtime_error when the file is missing, shorter than the
  /// mark, or not the file the mark describes.
  static GsdWriter reopen(const std::filesystem::path& path, const std::vector<std::string>& names, const GsdMark& mark);

  /// Adds a chunk of n x m values of `type` to the current frame; `name`
  /// must be one of the names given at creation, once per frame.
  void write_chunk(const std::string& name, GsdType type, std::uint64_t n, std::uint32_t m, const void* data);
  /// Writes the frame's chunks and index entries: the frame is then in the file.
  void end_frame();
  /// The file's state after the last whole frame.
  GsdMark mark() const { return mark_; }
  /// Whole frames in the file.
  std::uint64_t frames() const { return mark_.frames; }

 private:
  GsdWriter() = default;
  // An index entry, laid out as on disk (32 bytes, little-endian here).
  struct Entry {
    std::uint64_t frame = 0, n = 0;
    std::int64_t location = 0;
    std::uint32_t m = 0;
    std::uint16_t id = 0;
    std::uint8_t type = 0, flags = 0;
  };
  static_assert(sizeof(Entry) == 32 && std::is_trivially_copyable_v<Entry>, "entries are written as laid out in memory");
  struct Pending {
    std::uint16_t id;
    GsdType type;
    std::uint64_t n;
    std::uint32_t m;
    std::vector<unsigned char> bytes;
  };
  std::uint16_t id_of(const std::string& name) const;
  void write_at(std::uint64_t offset, const void* data, std::size_t size);
  void write_header();
  struct Close {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, Close> file_;
  std::filesystem::path path_;
  std::vector<std::string> names_;
  std::vector<Entry> index_;  // every entry so far
  std::vector<Pending> pending_;
  GsdMark mark_;
  std::string application_, schema_;
  std::uint32_t schema_version_ = 0;
  std::uint64_t namelist_location_ = 256, namelist_segments_ = 0;
};

}  // namespace polydem::run
