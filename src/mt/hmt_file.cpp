// SPDX-License-Identifier: GPL-3.0-or-later
// The .hmt reader and writer. The byte layout and the list of checks are in docs/hmt-format.md;
// keep the two in step.
#include "hpdsmt/mt/hmt_file.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "hpdsmt/mesh/exceptions.h"
#include "io/io_util.h"

namespace hpdsmt {
namespace {

namespace fs = std::filesystem;
using io_detail::str_cat;

constexpr std::array<char, 8> magic = {'H', 'P', 'D', 'S', 'M', 'T', '\r', '\n'};
constexpr std::uint32_t endian_tag = 0x01020304U;
constexpr std::uint32_t swapped_endian_tag = 0x04030201U;
constexpr std::uint64_t fixed_header_size = 24;  // magic, version, endianness, count, flags
constexpr std::uint64_t table_entry_size = 32;
constexpr std::uint64_t checksum_size = 4;
constexpr std::size_t chunk_bytes = 1 << 16;

// The sections this version knows, in the order the writer lays them out. Index k holds id k + 1.
enum Known : std::size_t { kSamples, kTriangles, kNodes, kArcs, kArcTriangles, kMetadata, kKnownCount };
struct KnownSection {
  std::uint32_t id;
  std::uint32_t element_size;
  const char* name;
};
constexpr std::array<KnownSection, kKnownCount> known_sections = {{
    {1, 72, "samples"},
    {2, 20, "triangles"},
    {3, 32, "nodes"},
    {4, 16, "arcs"},
    {5, 4, "arc_triangles"},
    {6, 1, "metadata"},
}};

std::optional<std::size_t> known_index(std::uint32_t id) {
  if (id >= 1 && id <= kKnownCount) return id - 1;
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// CRC-32 of IEEE 802.3 (reflected polynomial 0xEDB88320, initial value and final xor
// 0xFFFFFFFF), the one of zlib, PNG and gzip: CRC32("123456789") = 0xCBF43926.

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}
constexpr std::array<std::uint32_t, 256> crc_table = make_crc_table();

class Crc32 {
 public:
  void update(const unsigned char* bytes, std::size_t n) {
    std::uint32_t c = state_;
    for (std::size_t i = 0; i < n; ++i) c = crc_table[(c ^ bytes[i]) & 0xFFU] ^ (c >> 8);
    state_ = c;
  }
  [[nodiscard]] std::uint32_t value() const { return state_ ^ 0xFFFFFFFFU; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFU;
};

std::string hex32(std::uint32_t value) {
  static constexpr char hex_digits[] = "0123456789abcdef";
  std::string out = "0x";
  for (int shift = 28; shift >= 0; shift -= 4) out.push_back(hex_digits[(value >> shift) & 15U]);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Fixed little-endian records, field by field (never a struct dump: no padding, no host order).

template <class T>
void put(unsigned char*& p, T value) {
  io_detail::store(p, value, false);
  p += sizeof(T);
}
template <class T>
T get(const unsigned char*& p) {
  const T value = io_detail::load<T>(p, false);
  p += sizeof(T);
  return value;
}

// The fields of each record, in file order: one list serves the writer and the reader.
template <class Sample, class F>
void fields(Sample& s, F&& f) requires std::is_same_v<std::remove_const_t<Sample>, MtSample> {
  f(s.position.x);
  f(s.position.y);
  f(s.position.z);
  f(s.face);
  f(s.u);
  f(s.v);
  f(s.level);
  f(s.radius);
  f(s.alpha);
  f(s.beta);
}
template <class Triangle, class F>
void fields(Triangle& t, F&& f) requires std::is_same_v<std::remove_const_t<Triangle>, MtTriangle> {
  for (auto& v : t.vertices) f(v);
  f(t.creator);
  f(t.destroyer);
}
template <class Node, class F>
void fields(Node& n, F&& f) requires std::is_same_v<std::remove_const_t<Node>, MtNode> {
  f(n.sample);
  f(n.level);
  f(n.alpha);
  f(n.beta);
  f(n.hausdorff_bound);
}
template <class Arc, class F>
void fields(Arc& a, F&& f) requires std::is_same_v<std::remove_const_t<Arc>, MtArc> {
  f(a.from);
  f(a.to);
  f(a.first_triangle);
  f(a.triangle_count);
}
template <class Index, class F>
void fields(Index& index, F&& f) requires std::is_same_v<std::remove_const_t<Index>, std::uint32_t> {
  f(index);
}

template <class T>
void encode(const T& record, unsigned char* p) {
  fields(record, [&p](const auto& value) { put(p, value); });
}
template <class T>
void decode(const unsigned char* p, T& record) {
  fields(record, [&p](auto& value) { value = get<std::remove_reference_t<decltype(value)>>(p); });
}

/// Encodes the records of one vector chunk by chunk and hands each chunk to `sink`.
template <class T, class Sink>
void encode_records(const std::vector<T>& items, std::size_t element_size, Sink& sink) {
  const std::size_t per_chunk = chunk_bytes / element_size;
  std::vector<unsigned char> buffer(per_chunk * element_size);
  for (std::size_t first = 0; first < items.size(); first += per_chunk) {
    const std::size_t n = std::min(per_chunk, items.size() - first);
    for (std::size_t i = 0; i < n; ++i) encode(items[first + i], buffer.data() + i * element_size);
    sink(buffer.data(), n * element_size);
  }
}

/// The bytes of known section k, in chunks.
template <class Sink>
void emit_section(const MultiTriangulation& mt, std::size_t k, Sink& sink) {
  const std::size_t element_size = known_sections[k].element_size;
  switch (k) {
    case kSamples: encode_records(mt.samples, element_size, sink); break;
    case kTriangles: encode_records(mt.triangles, element_size, sink); break;
    case kNodes: encode_records(mt.nodes, element_size, sink); break;
    case kArcs: encode_records(mt.arcs, element_size, sink); break;
    case kArcTriangles: encode_records(mt.arc_triangles, element_size, sink); break;
    default:
      if (!mt.metadata_json.empty()) {
        sink(reinterpret_cast<const unsigned char*>(mt.metadata_json.data()), mt.metadata_json.size());
      }
      break;
  }
}

std::uint64_t element_count(const MultiTriangulation& mt, std::size_t k) {
  switch (k) {
    case kSamples: return mt.samples.size();
    case kTriangles: return mt.triangles.size();
    case kNodes: return mt.nodes.size();
    case kArcs: return mt.arcs.size();
    case kArcTriangles: return mt.arc_triangles.size();
    default: return mt.metadata_json.size();
  }
}

/// Decodes n records of known section k and appends them to the MT.
void decode_records(std::size_t k, const unsigned char* p, std::size_t n, MultiTriangulation& mt) {
  const std::size_t step = known_sections[k].element_size;
  const auto append = [&](auto& items) {
    const std::size_t old_size = items.size();
    items.resize(old_size + n);
    for (std::size_t i = 0; i < n; ++i) decode(p + i * step, items[old_size + i]);
  };
  switch (k) {
    case kSamples: append(mt.samples); break;
    case kTriangles: append(mt.triangles); break;
    case kNodes: append(mt.nodes); break;
    case kArcs: append(mt.arcs); break;
    case kArcTriangles: append(mt.arc_triangles); break;
    default: mt.metadata_json.append(reinterpret_cast<const char*>(p), n); break;
  }
}

void reserve_records(std::size_t k, std::size_t n, MultiTriangulation& mt) {
  switch (k) {
    case kSamples: mt.samples.reserve(n); break;
    case kTriangles: mt.triangles.reserve(n); break;
    case kNodes: mt.nodes.reserve(n); break;
    case kArcs: mt.arcs.reserve(n); break;
    case kArcTriangles: mt.arc_triangles.reserve(n); break;
    default: mt.metadata_json.reserve(n); break;
  }
}

// ---------------------------------------------------------------------------------------------
// Semantic checks, shared by the writer (which refuses to write what the reader would refuse)
// and the reader (which adds the file offset of the offending field).

/// Offset of the first byte that does not start or continue a valid UTF-8 sequence
/// (overlong forms, surrogates and code points above U+10FFFF are invalid).
std::optional<std::size_t> first_invalid_utf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t length = 0;
    std::uint32_t code = 0;
    std::uint32_t smallest = 0;
    if ((c & 0xE0U) == 0xC0U) {
      length = 2;
      code = c & 0x1FU;
      smallest = 0x80;
    } else if ((c & 0xF0U) == 0xE0U) {
      length = 3;
      code = c & 0x0FU;
      smallest = 0x800;
    } else if ((c & 0xF8U) == 0xF0U) {
      length = 4;
      code = c & 0x07U;
      smallest = 0x10000;
    } else {
      return i;
    }
    if (text.size() - i < length) return i;
    for (std::size_t k = 1; k < length; ++k) {
      const auto d = static_cast<unsigned char>(text[i + k]);
      if ((d & 0xC0U) != 0x80U) return i;
      code = (code << 6) | (d & 0x3FU);
    }
    if (code < smallest || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return i;
    i += length;
  }
  return std::nullopt;
}

struct Problem {
  std::size_t section;  ///< known section index
  std::uint64_t byte;   ///< offset inside that section
  std::string what;
};

std::optional<Problem> find_problem(const MultiTriangulation& mt) {
  const std::uint64_t samples = mt.samples.size();
  const std::uint64_t triangles = mt.triangles.size();
  const std::uint64_t nodes = mt.nodes.size();
  const std::uint64_t labels = mt.arc_triangles.size();
  if (nodes < 2) {
    return Problem{kNodes, 0, str_cat("the MT has ", nodes, " node(s); it needs at least a root and a drain")};
  }
  for (std::size_t i = 0; i < mt.nodes.size(); ++i) {
    const std::uint32_t s = mt.nodes[i].sample;
    if (s != MultiTriangulation::invalid && s >= samples) {
      return Problem{kNodes, i * known_sections[kNodes].element_size,
                     str_cat("node ", i, " removes sample ", s, ", but there are only ", samples, " samples")};
    }
  }
  for (std::size_t i = 0; i < mt.triangles.size(); ++i) {
    const MtTriangle& t = mt.triangles[i];
    const std::uint64_t at = i * known_sections[kTriangles].element_size;
    for (std::size_t k = 0; k < 3; ++k) {
      if (t.vertices[k] >= samples) {
        return Problem{kTriangles, at + 4 * k,
                       str_cat("triangle ", i, " vertex ", k, " is sample ", t.vertices[k], ", but there are only ",
                               samples, " samples")};
      }
    }
    if (t.creator >= nodes) {
      return Problem{kTriangles, at + 12,
                     str_cat("triangle ", i, " creator is node ", t.creator, ", but there are only ", nodes, " nodes")};
    }
    if (t.destroyer >= nodes) {
      return Problem{kTriangles, at + 16,
                     str_cat("triangle ", i, " destroyer is node ", t.destroyer, ", but there are only ", nodes,
                             " nodes")};
    }
  }
  for (std::size_t i = 0; i < mt.arcs.size(); ++i) {
    const MtArc& a = mt.arcs[i];
    const std::uint64_t at = i * known_sections[kArcs].element_size;
    if (a.from >= nodes || a.to >= nodes) {
      return Problem{kArcs, at + (a.from >= nodes ? 0 : 4),
                     str_cat("arc ", i, " goes from node ", a.from, " to node ", a.to, ", but there are only ", nodes,
                             " nodes")};
    }
    if (std::uint64_t{a.first_triangle} + a.triangle_count > labels) {
      return Problem{kArcs, at + 8,
                     str_cat("arc ", i, " is labelled by arc_triangles [", a.first_triangle, ", ",
                             std::uint64_t{a.first_triangle} + a.triangle_count, "), but there are only ", labels,
                             " of them")};
    }
  }
  for (std::size_t i = 0; i < mt.arc_triangles.size(); ++i) {
    if (mt.arc_triangles[i] >= triangles) {
      return Problem{kArcTriangles, i * known_sections[kArcTriangles].element_size,
                     str_cat("arc_triangles[", i, "] is triangle ", mt.arc_triangles[i], ", but there are only ",
                             triangles, " triangles")};
    }
  }
  if (const auto bad = first_invalid_utf8(mt.metadata_json)) {
    return Problem{kMetadata, *bad, "the metadata is not valid UTF-8"};
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Reading.

struct Entry {
  std::uint32_t id = 0;
  std::uint64_t offset = 0;
  std::uint64_t size = 0;
  std::uint32_t crc = 0;
  std::uint32_t element_size = 0;
  std::uint64_t table_at = 0;  ///< file offset of the table entry
  std::optional<std::size_t> known;

  [[nodiscard]] std::string name() const {
    return known ? str_cat("'", known_sections[*known].name, "'") : str_cat("with unknown id ", id);
  }
};

void read_exact(io_detail::InputFile& in, void* destination, std::size_t n) {
  const std::uint64_t at = in.offset();
  if (!in.read(destination, n)) in.fail_byte(at, "unexpected end of file (did it change while being read?)");
}

/// Reads one section from its offset, verifies its checksum and decodes it if it is known.
void read_section(io_detail::InputFile& in, const Entry& e, MultiTriangulation& mt) {
  in.seek(e.offset);
  const std::size_t step = e.known ? e.element_size : 1;
  const std::size_t chunk = std::max<std::size_t>(1, chunk_bytes / step) * step;
  std::vector<unsigned char> buffer(static_cast<std::size_t>(std::min<std::uint64_t>(chunk, e.size)));
  if (e.known) reserve_records(*e.known, static_cast<std::size_t>(e.size / step), mt);
  Crc32 crc;
  for (std::uint64_t done = 0; done < e.size;) {
    const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(buffer.size(), e.size - done));
    read_exact(in, buffer.data(), n);
    crc.update(buffer.data(), n);
    if (e.known) decode_records(*e.known, buffer.data(), n / step, mt);
    done += n;
  }
  if (crc.value() != e.crc) {
    in.fail_byte(e.offset, str_cat("checksum mismatch in section ", e.name(), " (stored ", hex32(e.crc),
                                   ", computed ", hex32(crc.value()), ")"));
  }
}

/// Bytes that no section covers (room a future writer may leave for alignment) must be zero,
/// so that every byte of the file is checked by something.
void check_unused_bytes(io_detail::InputFile& in, std::uint64_t begin, std::uint64_t end) {
  in.seek(begin);
  std::vector<unsigned char> buffer(static_cast<std::size_t>(std::min<std::uint64_t>(chunk_bytes, end - begin)));
  for (std::uint64_t at = begin; at < end;) {
    const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(buffer.size(), end - at));
    read_exact(in, buffer.data(), n);
    for (std::size_t i = 0; i < n; ++i) {
      if (buffer[i] != 0) {
        in.fail_byte(at + i, "byte outside every section is not zero (corrupt file or data appended to it)");
      }
    }
    at += n;
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------

void write_hmt(const MultiTriangulation& mt, const std::filesystem::path& file) {
  if (const auto problem = find_problem(mt)) {
    throw InvalidArgument(str_cat(file.string(), ": cannot write the MT: ", problem->what));
  }

  std::array<std::uint64_t, kKnownCount> sizes{};
  std::array<std::uint32_t, kKnownCount> crcs{};
  for (std::size_t k = 0; k < kKnownCount; ++k) {
    sizes[k] = element_count(mt, k) * known_sections[k].element_size;
    Crc32 crc;
    auto add = [&crc](const unsigned char* bytes, std::size_t n) { crc.update(bytes, n); };
    emit_section(mt, k, add);
    crcs[k] = crc.value();
  }

  const std::uint64_t header_size = fixed_header_size + kKnownCount * table_entry_size + checksum_size;
  std::vector<unsigned char> header(static_cast<std::size_t>(header_size));
  unsigned char* p = header.data();
  std::memcpy(p, magic.data(), magic.size());
  p += magic.size();
  put(p, hmt_format_version);
  put(p, endian_tag);
  put(p, static_cast<std::uint32_t>(kKnownCount));
  put(p, std::uint32_t{0});  // flags
  std::uint64_t offset = header_size;
  for (std::size_t k = 0; k < kKnownCount; ++k) {
    put(p, known_sections[k].id);
    put(p, std::uint32_t{0});  // reserved
    put(p, offset);
    put(p, sizes[k]);
    put(p, crcs[k]);
    put(p, known_sections[k].element_size);
    offset += sizes[k];
  }
  Crc32 header_crc;
  header_crc.update(header.data(), header.size() - checksum_size);
  put(p, header_crc.value());

  io_detail::OutputFile out(file);
  out.write(header.data(), header.size());
  auto write = [&out](const unsigned char* bytes, std::size_t n) { out.write(bytes, n); };
  for (std::size_t k = 0; k < kKnownCount; ++k) emit_section(mt, k, write);
  out.commit();
}

MultiTriangulation read_hmt(const std::filesystem::path& file) {
  io_detail::InputFile in(file);
  const std::uint64_t file_size = in.size();

  std::array<unsigned char, fixed_header_size> fixed{};
  const auto have = static_cast<std::size_t>(std::min<std::uint64_t>(file_size, fixed_header_size));
  read_exact(in, fixed.data(), have);
  const std::size_t magic_have = std::min(have, magic.size());
  if (std::memcmp(fixed.data(), magic.data(), magic_have) != 0) {
    if (have >= 7 && std::memcmp(fixed.data(), "HPDSMT\n", 7) == 0) {
      in.fail("not an .hmt file (its magic lost the '\\r': was it copied in text mode?)");
    }
    in.fail("not an .hmt file (wrong magic bytes)");
  }
  const std::uint64_t smallest = fixed_header_size + checksum_size;
  if (file_size < smallest) {
    in.fail(str_cat("truncated file: ", file_size, " bytes, but an .hmt header needs at least ", smallest));
  }

  const std::uint32_t tag = io_detail::load<std::uint32_t>(fixed.data() + 12, false);
  if (tag == swapped_endian_tag) in.fail_byte(12, "big-endian file, not supported (.hmt files are little-endian)");
  if (tag != endian_tag) in.fail_byte(12, str_cat("corrupt endianness tag ", hex32(tag)));

  const std::uint32_t version = io_detail::load<std::uint32_t>(fixed.data() + 8, false);
  if (version > hmt_format_version) {
    in.fail(str_cat("written by a newer hpdsmt (format version ", version, ", this build reads up to ",
                    hmt_format_version, ")"));
  }
  if (version == 0) in.fail_byte(8, "invalid format version 0");

  // The table size is bounded by the file size before anything is allocated for it.
  const std::uint32_t count = io_detail::load<std::uint32_t>(fixed.data() + 16, false);
  const std::uint64_t header_size = fixed_header_size + std::uint64_t{count} * table_entry_size + checksum_size;
  if (header_size > file_size) {
    in.fail(str_cat("truncated file: the header lists ", count, " sections, so it needs ", header_size,
                    " bytes, but the file has ", file_size));
  }
  std::vector<unsigned char> header(static_cast<std::size_t>(header_size));
  std::memcpy(header.data(), fixed.data(), fixed.size());
  read_exact(in, header.data() + fixed_header_size, header.size() - fixed_header_size);
  Crc32 header_crc;
  header_crc.update(header.data(), header.size() - checksum_size);
  const std::uint32_t stored_header_crc =
      io_detail::load<std::uint32_t>(header.data() + header.size() - checksum_size, false);
  if (stored_header_crc != header_crc.value()) {
    in.fail_byte(header_size - checksum_size,
                 str_cat("header checksum mismatch (stored ", hex32(stored_header_crc), ", computed ",
                         hex32(header_crc.value()), "): the header or the section table is corrupt"));
  }
  const std::uint32_t flags = io_detail::load<std::uint32_t>(fixed.data() + 20, false);
  if (flags != 0) in.fail_byte(20, str_cat("unknown flags ", hex32(flags), " (version 1 defines none)"));

  // The section table.
  std::vector<Entry> entries(count);
  std::array<const Entry*, kKnownCount> found{};
  for (std::uint32_t j = 0; j < count; ++j) {
    Entry& e = entries[j];
    e.table_at = fixed_header_size + std::uint64_t{j} * table_entry_size;
    const unsigned char* q = header.data() + e.table_at;
    e.id = get<std::uint32_t>(q);
    const auto reserved = get<std::uint32_t>(q);
    e.offset = get<std::uint64_t>(q);
    e.size = get<std::uint64_t>(q);
    e.crc = get<std::uint32_t>(q);
    e.element_size = get<std::uint32_t>(q);
    e.known = known_index(e.id);
    if (reserved != 0) in.fail_byte(e.table_at + 4, str_cat("section ", e.name(), ": reserved field is not 0"));
    if (e.known) {
      if (found[*e.known] != nullptr) in.fail_byte(e.table_at, str_cat("second section ", e.name()));
      found[*e.known] = &e;
      if (e.element_size != known_sections[*e.known].element_size) {
        in.fail_byte(e.table_at + 28, str_cat("section ", e.name(), " has element size ", e.element_size,
                                              ", but format version 1 stores ", known_sections[*e.known].element_size,
                                              "-byte records"));
      }
    } else if (e.element_size == 0) {
      in.fail_byte(e.table_at + 28, str_cat("section ", e.name(), " has element size 0"));
    }
    if (e.offset < header_size) {
      in.fail_byte(e.table_at + 8, str_cat("section ", e.name(), " starts at byte ", e.offset,
                                           ", inside the header (which ends at byte ", header_size, ")"));
    }
    if (e.offset > file_size || e.size > file_size - e.offset) {
      in.fail_byte(e.table_at + 16, str_cat("section ", e.name(), " (", e.size, " bytes at byte ", e.offset,
                                            ") runs past the end of the file (", file_size,
                                            " bytes): truncated file?"));
    }
    if (e.size % e.element_size != 0) {
      in.fail_byte(e.table_at + 16, str_cat("section ", e.name(), " has ", e.size,
                                            " bytes, not a multiple of its element size ", e.element_size));
    }
  }
  for (std::size_t k = 0; k < kKnownCount; ++k) {
    if (found[k] == nullptr) in.fail(str_cat("missing mandatory section '", known_sections[k].name, "'"));
  }

  std::vector<std::size_t> order(entries.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return entries[a].offset != entries[b].offset ? entries[a].offset < entries[b].offset : a < b;
  });
  const Entry* furthest = nullptr;  // the nonempty section ending last so far
  for (std::size_t j : order) {
    const Entry& e = entries[j];
    if (e.size == 0) continue;
    if (furthest != nullptr && e.offset < furthest->offset + furthest->size) {
      in.fail_byte(e.offset, str_cat("sections ", furthest->name(), " and ", e.name(), " overlap"));
    }
    furthest = &e;
  }

  // The sections, in file order; every byte is covered by a checksum or must be zero.
  MultiTriangulation mt;
  std::uint64_t covered = header_size;
  for (std::size_t j : order) {
    const Entry& e = entries[j];
    if (e.size == 0) continue;
    if (e.offset > covered) check_unused_bytes(in, covered, e.offset);
    read_section(in, e, mt);
    covered = e.offset + e.size;
  }
  if (covered < file_size) check_unused_bytes(in, covered, file_size);

  if (const auto problem = find_problem(mt)) {
    in.fail_byte(found[problem->section]->offset + problem->byte, problem->what);
  }
  return mt;
}

}  // namespace hpdsmt
