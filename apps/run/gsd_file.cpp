#include "gsd_file.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <stdexcept>
#include <unistd.h>

namespace polydem::run {

static_assert(std::endian::native == std::endian::little, "GSD files are written in the host's byte order: little-endian here");

namespace {

constexpr std::uint64_t kMagic = 0x65DF65DF65DF65DFull;
constexpr std::uint32_t version(int major, int minor) {
  return (static_cast<std::uint32_t>(major) << 16) | static_cast<std::uint32_t>(minor);
}
constexpr std::size_t kHeader = 256, kEntry = 32, kSegment = 64;
constexpr std::uint64_t kFirstCapacity = 128;  // index entries at first

std::size_t type_size(GsdType t) {
  switch (t) {
    case GsdType::uint8: case GsdType::int8: case GsdType::character: return 1;
    case GsdType::uint16: case GsdType::int16: return 2;
    case GsdType::uint32: case GsdType::int32: case GsdType::float32: return 4;
    case GsdType::uint64: case GsdType::int64: case GsdType::float64: return 8;
  }
  return 0;
}


std::runtime_error io_error(const std::filesystem::path& path, const std::string& what) {
  return std::runtime_error("trajectory '" + path.string() + "': " + what + " (" + std::strerror(errno) + ")");
}

}  // namespace

void GsdWriter::write_at(std::uint64_t offset, const void* data, std::size_t size) {
  if (size == 0) return;
  if (std::fseek(file_.get(), static_cast<long>(offset), SEEK_SET) != 0 || std::fwrite(data, 1, size, file_.get()) != size)
    throw io_error(path_, "cannot write");
}

void GsdWriter::write_header() {
  unsigned char h[kHeader] = {};
  const std::uint64_t fields[5] = {kMagic, mark_.index_location, mark_.index_capacity, namelist_location_, namelist_segments_};
  std::memcpy(h, fields, sizeof fields);
  const std::uint32_t versions[2] = {schema_version_, version(2, 0)};
  std::memcpy(h + 40, versions, sizeof versions);
  std::memcpy(h + 48, application_.data(), std::min<std::size_t>(application_.size(), 63));
  std::memcpy(h + 112, schema_.data(), std::min<std::size_t>(schema_.size(), 63));
  write_at(0, h, kHeader);
}

GsdWriter GsdWriter::create(const std::filesystem::path& path, const std::vector<std::string>& names,
                            const std::string& application, const std::string& schema, int schema_major, int schema_minor) {
  if (names.empty() || names.size() > 65535) throw std::invalid_argument("GsdWriter: 1 to 65535 chunk names");
  GsdWriter w;
  w.path_ = path;
  w.names_ = names;
  w.application_ = application;
  w.schema_ = schema;
  w.schema_version_ = version(schema_major, schema_minor);
  std::string list;
  for (const std::string& n : names) {
    if (n.empty() || n.find('\0') != std::string::npos) throw std::invalid_argument("GsdWriter: a chunk name is empty");
    list += n;
    list += '\0';
  }
  list += '\0';  // an empty name ends the list (and the block ends in a 0)
  w.namelist_segments_ = (list.size() + kSegment - 1) / kSegment;
  list.resize(w.namelist_segments_ * kSegment, '\0');
  w.file_.reset(std::fopen(path.c_str(), "w+b"));
  if (!w.file_) throw io_error(path, "cannot create");
  w.mark_.index_location = kHeader + list.size();
  w.mark_.index_capacity = kFirstCapacity;
  w.mark_.file_size = w.mark_.index_location + kFirstCapacity * kEntry;
  w.write_header();
  w.write_at(w.namelist_location_, list.data(), list.size());
  const std::vector<unsigned char> zeros(kFirstCapacity * kEntry, 0);
  w.write_at(w.mark_.index_location, zeros.data(), zeros.size());
  if (std::fflush(w.file_.get()) != 0) throw io_error(path, "cannot write");
  return w;
}

GsdWriter GsdWriter::reopen(const std::filesystem::path& path, const std::vector<std::string>& names, const GsdMark& mark) {
  GsdWriter w;
  w.path_ = path;
  w.names_ = names;
  w.file_.reset(std::fopen(path.c_str(), "r+b"));
  if (!w.file_) throw io_error(path, "cannot reopen to continue it");
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size < mark.file_size)
    throw std::runtime_error("trajectory '" + path.string() + "' is shorter (" + std::to_string(ec ? 0 : size) +
                             " bytes) than at the checkpoint (" + std::to_string(mark.file_size) +
                             " bytes): it was changed after the run wrote it");
  unsigned char h[kHeader];
  if (std::fread(h, 1, kHeader, w.file_.get()) != kHeader) throw io_error(path, "cannot read its header");
  std::uint64_t fields[5];
  std::memcpy(fields, h, sizeof fields);
  std::memcpy(&w.schema_version_, h + 40, 4);
  w.application_.assign(reinterpret_cast<const char*>(h + 48), strnlen(reinterpret_cast<const char*>(h + 48), 64));
  w.schema_.assign(reinterpret_cast<const char*>(h + 112), strnlen(reinterpret_cast<const char*>(h + 112), 64));
  w.namelist_location_ = fields[3];
  w.namelist_segments_ = fields[4];
  // Its name list must be the one the run writes.
  std::string expected;
  for (const std::string& n : names) expected += n + '\0';
  std::string list(w.namelist_segments_ * kSegment, '\0');
  if (fields[0] != kMagic || w.namelist_location_ != kHeader || list.size() < expected.size() + 1 ||
      std::fseek(w.file_.get(), static_cast<long>(kHeader), SEEK_SET) != 0 ||
      std::fread(list.data(), 1, list.size(), w.file_.get()) != list.size() || list.compare(0, expected.size(), expected) != 0 ||
      mark.index_location < kHeader + list.size() || mark.index_location + mark.index_capacity * kEntry > mark.file_size ||
      mark.entries > mark.index_capacity)
    throw std::runtime_error("trajectory '" + path.string() + "' is not the file this run's checkpoint describes");
  w.mark_ = mark;
  // The entries up to the mark, read back (a larger index needs them all).
  w.index_.resize(mark.entries);
  const std::size_t bytes = mark.entries * kEntry;
  if (bytes && (std::fseek(w.file_.get(), static_cast<long>(mark.index_location), SEEK_SET) != 0 ||
                std::fread(w.index_.data(), 1, bytes, w.file_.get()) != bytes))
    throw io_error(path, "cannot read its index");
  for (std::uint64_t k = 0; k < mark.entries; ++k) {
    const Entry& x = w.index_[k];
    if (x.location <= 0 || static_cast<std::uint64_t>(x.location) >= mark.file_size || x.id >= names.size())
      throw std::runtime_error("trajectory '" + path.string() + "' has a damaged index entry " + std::to_string(k));
  }
  // Cut back: what came after the mark goes, the index's free room is
  // empty again, and the header says where the index was then.
  if (std::fflush(w.file_.get()) != 0 || ::ftruncate(fileno(w.file_.get()), static_cast<off_t>(mark.file_size)) != 0)
    throw io_error(path, "cannot cut it back to the checkpoint");
  const std::vector<unsigned char> zeros((mark.index_capacity - mark.entries) * kEntry, 0);
  w.write_at(mark.index_location + mark.entries * kEntry, zeros.data(), zeros.size());
  w.write_header();
  if (std::fflush(w.file_.get()) != 0) throw io_error(path, "cannot write");
  return w;
}

std::uint16_t GsdWriter::id_of(const std::string& name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it == names_.end()) throw std::invalid_argument("GsdWriter: chunk '" + name + "' was not named at creation");
  return static_cast<std::uint16_t>(it - names_.begin());
}

void GsdWriter::write_chunk(const std::string& name, GsdType type, std::uint64_t n, std::uint32_t m, const void* data) {
  if (n == 0 || m == 0) throw std::invalid_argument("GsdWriter: chunk '" + name + "' has no values");
  const std::uint16_t id = id_of(name);
  for (const Pending& p : pending_)
    if (p.id == id) throw std::invalid_argument("GsdWriter: chunk '" + name + "' twice in one frame");
  Pending p{id, type, n, m, {}};
  const auto* b = static_cast<const unsigned char*>(data);
  p.bytes.assign(b, b + n * m * type_size(type));
  pending_.push_back(std::move(p));
}

void GsdWriter::end_frame() {
  if (pending_.empty()) throw std::invalid_argument("GsdWriter: a frame needs at least one chunk");
  // Entries in a frame sorted by name id (the specification's order).
  std::sort(pending_.begin(), pending_.end(), [](const Pending& a, const Pending& b) { return a.id < b.id; });
  GsdMark m = mark_;
  const std::size_t first = index_.size();
  for (const Pending& p : pending_) {
    write_at(m.file_size, p.bytes.data(), p.bytes.size());
    index_.push_back(Entry{m.frames, p.n, static_cast<std::int64_t>(m.file_size), p.m, p.id, static_cast<std::uint8_t>(p.type), 0});
    m.file_size += p.bytes.size();
  }
  pending_.clear();
  if (index_.size() <= m.index_capacity) {
    write_at(m.index_location + first * kEntry, index_.data() + first, (index_.size() - first) * kEntry);
  } else {
    // A new index after the data, twice as large; then the header.
    std::uint64_t capacity = m.index_capacity;
    while (capacity < index_.size()) capacity *= 2;
    std::vector<Entry> e(index_);
    e.resize(capacity);  // the free room: entries at location 0
    m.index_location = m.file_size;
    m.index_capacity = capacity;
    write_at(m.index_location, e.data(), capacity * kEntry);
    m.file_size += capacity * kEntry;
    mark_.index_location = m.index_location;
    mark_.index_capacity = m.index_capacity;
    write_header();
  }
  if (std::fflush(file_.get()) != 0) throw io_error(path_, "cannot write");
  m.entries = index_.size();
  ++m.frames;
  mark_ = m;
}

}  // namespace polydem::run
