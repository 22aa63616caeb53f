// SPDX-License-Identifier: GPL-3.0-or-later
// The .hmt format: bit-exact round trips, the documented byte layout, refusal of every
// corruption (flipped bytes, truncation, bad tables, bad indices) and atomic writes.
#include "hpdsmt/mt/hmt_file.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hpdsmt/mesh/exceptions.h"
#include "test_paths.h"

using namespace hpdsmt;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  return ::hpdsmt::test::scratch_dir("mt/hmt_" + name);
}

// An independent, bitwise CRC-32 (IEEE 802.3), to check the library's table-driven one.
std::uint32_t crc32(std::string_view bytes) {
  std::uint32_t c = 0xFFFFFFFFU;
  for (char ch : bytes) {
    c ^= static_cast<unsigned char>(ch);
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? (c >> 1) ^ 0xEDB88320U : c >> 1;
  }
  return c ^ 0xFFFFFFFFU;
}

std::uint64_t get_le(const std::string& bytes, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes.at(at + static_cast<std::size_t>(i)));
  return v;
}
std::uint32_t get32(const std::string& bytes, std::size_t at) {
  return static_cast<std::uint32_t>(get_le(bytes, at, 4));
}
std::uint64_t get64(const std::string& bytes, std::size_t at) {
  return get_le(bytes, at, 8);
}
void set_le(std::string& bytes, std::size_t at, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) {
    bytes.at(at + static_cast<std::size_t>(i)) = static_cast<char>(v & 0xFFU);
    v >>= 8;
  }
}
void set32(std::string& bytes, std::size_t at, std::uint32_t v) {
  set_le(bytes, at, v, 4);
}
void set64(std::string& bytes, std::size_t at, std::uint64_t v) {
  set_le(bytes, at, v, 8);
}
void append32(std::string& bytes, std::uint32_t v) {
  bytes.append(4, '\0');
  set32(bytes, bytes.size() - 4, v);
}
void append64(std::string& bytes, std::uint64_t v) {
  bytes.append(8, '\0');
  set64(bytes, bytes.size() - 8, v);
}

constexpr std::size_t kFixed = 24;
constexpr std::size_t kEntry = 32;

std::size_t header_size(const std::string& bytes) {
  return kFixed + kEntry * get32(bytes, 16) + 4;
}
std::size_t entry_at(std::size_t j) {
  return kFixed + kEntry * j;
}
/// Recomputes the header checksum after the header or table was patched.
void reseal_header(std::string& bytes) {
  const std::size_t end = header_size(bytes) - 4;
  set32(bytes, end, crc32(std::string_view(bytes).substr(0, end)));
}

/// A file taken apart into its sections, so that a test can change their contents and put the
/// file back together with correct offsets and checksums.
struct Image {
  struct Section {
    std::uint32_t id = 0;
    std::uint32_t element_size = 0;
    std::string data;
  };
  std::string fixed;  // magic, version, endianness, count (rewritten), flags
  std::vector<Section> sections;

  static Image parse(const std::string& bytes) {
    Image image;
    image.fixed = bytes.substr(0, kFixed);
    for (std::size_t j = 0; j < get32(bytes, 16); ++j) {
      const std::size_t e = entry_at(j);
      image.sections.push_back({get32(bytes, e), get32(bytes, e + 28), bytes.substr(get64(bytes, e + 8), get64(bytes, e + 16))});
    }
    return image;
  }
  Section& section(std::uint32_t id) {
    for (Section& s : sections) {
      if (s.id == id) return s;
    }
    throw std::logic_error("no such section");
  }
  /// `padding` zero bytes before every section.
  [[nodiscard]] std::string serialize(std::size_t padding = 0) const {
    std::string out = fixed;
    set32(out, 16, static_cast<std::uint32_t>(sections.size()));
    std::uint64_t offset = kFixed + kEntry * sections.size() + 4;
    for (const Section& s : sections) {
      offset += padding;
      append32(out, s.id);
      append32(out, 0);
      append64(out, offset);
      append64(out, s.data.size());
      append32(out, crc32(s.data));
      append32(out, s.element_size);
      offset += s.data.size();
    }
    append32(out, crc32(out));
    for (const Section& s : sections) out += std::string(padding, '\0') + s.data;
    return out;
  }
};

enum : std::uint32_t { kSamples = 1, kTriangles = 2, kNodes = 3, kArcs = 4, kArcTriangles = 5, kMetadata = 6 };

/// An octahedron as the root; node 1 removes the bottom vertex, node 2 the top one, each
/// replacing its four triangles by two; the drain removes the last four. Indices are consistent,
/// the geometry is made up. Odd doubles (-0, a denormal, infinity, a NaN with a payload) test
/// that values are stored bit for bit.
MultiTriangulation sample_mt() {
  MultiTriangulation mt;
  const Vec3 p[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (std::uint32_t i = 0; i < 6; ++i) {
    MtSample s;
    s.position = p[i];
    s.face = 10 + i;
    s.u = 0.1 * i;
    s.v = i == 0 ? -0.0 : 1.0 / 3.0 + i;
    s.level = 1 + i % 3;
    s.radius = i == 1 ? std::numeric_limits<double>::denorm_min() : 0.25 * (i + 1);
    s.alpha = 1e-300 * i;
    s.beta = -1e300 * i;
    mt.samples.push_back(s);
  }
  const std::array<std::array<std::uint32_t, 3>, 8> faces = {{
      {0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}}};
  for (std::uint32_t i = 0; i < 8; ++i) mt.triangles.push_back({faces[i], 0, i < 4 ? 2U : 1U});
  mt.triangles.push_back({{0, 2, 1}, 1, 3});
  mt.triangles.push_back({{0, 1, 3}, 1, 3});
  mt.triangles.push_back({{0, 1, 2}, 2, 3});
  mt.triangles.push_back({{0, 3, 1}, 2, 3});
  double nan;
  const std::uint64_t nan_bits = 0x7FF8000000C0FFEEULL;
  std::memcpy(&nan, &nan_bits, sizeof nan);
  const std::uint32_t none = MultiTriangulation::invalid;
  mt.nodes.push_back({none, 0, nan, 0.0, std::numeric_limits<double>::infinity()});
  mt.nodes.push_back({5, 2, 0.3, 0.7, 0.125});
  mt.nodes.push_back({4, 1, 0.6, 0.9, 0.5});
  mt.nodes.push_back({none, 0, 0.0, -0.0, 0.0});
  mt.arcs = {{0, 1, 0, 4}, {0, 2, 4, 4}, {1, 3, 8, 2}, {2, 3, 10, 2}};
  mt.arc_triangles = {4, 5, 6, 7, 0, 1, 2, 3, 8, 9, 10, 11};
  mt.metadata_json = R"({"seed":1})";
  return mt;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

/// Every field equal, doubles bit for bit.
bool identical(const MultiTriangulation& a, const MultiTriangulation& b) {
  if (a.samples.size() != b.samples.size() || a.triangles.size() != b.triangles.size() ||
      a.nodes.size() != b.nodes.size() || a.arcs.size() != b.arcs.size() || a.arc_triangles != b.arc_triangles ||
      a.metadata_json != b.metadata_json) {
    return false;
  }
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const MtSample& s = a.samples[i];
    const MtSample& t = b.samples[i];
    if (!same_bits(s.position.x, t.position.x) || !same_bits(s.position.y, t.position.y) ||
        !same_bits(s.position.z, t.position.z) || s.face != t.face || !same_bits(s.u, t.u) || !same_bits(s.v, t.v) ||
        s.level != t.level || !same_bits(s.radius, t.radius) || !same_bits(s.alpha, t.alpha) ||
        !same_bits(s.beta, t.beta)) {
      return false;
    }
  }
  for (std::size_t i = 0; i < a.triangles.size(); ++i) {
    const MtTriangle& s = a.triangles[i];
    const MtTriangle& t = b.triangles[i];
    if (s.vertices != t.vertices || s.creator != t.creator || s.destroyer != t.destroyer) return false;
  }
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    const MtNode& s = a.nodes[i];
    const MtNode& t = b.nodes[i];
    if (s.sample != t.sample || s.level != t.level || !same_bits(s.alpha, t.alpha) || !same_bits(s.beta, t.beta) ||
        !same_bits(s.hausdorff_bound, t.hausdorff_bound)) {
      return false;
    }
  }
  for (std::size_t i = 0; i < a.arcs.size(); ++i) {
    const MtArc& s = a.arcs[i];
    const MtArc& t = b.arcs[i];
    if (s.from != t.from || s.to != t.to || s.first_triangle != t.first_triangle ||
        s.triangle_count != t.triangle_count) {
      return false;
    }
  }
  return true;
}

/// The message of the IoError that reading `bytes` throws (empty, with a test failure, if none).
std::string read_error(const fs::path& file, std::string_view bytes) {
  ::hpdsmt::test::write_file(file, bytes);
  try {
    (void)read_hmt(file);
  } catch (const IoError& e) {
    return e.what();
  }
  ADD_FAILURE() << "read_hmt accepted a corrupt file";
  return {};
}

#define EXPECT_HAS(text, piece) EXPECT_NE(std::string(text).find(piece), std::string::npos) << (text)

std::string sample_file_bytes(const fs::path& dir) {
  const fs::path file = dir / "sample.hmt";
  write_hmt(sample_mt(), file);
  return ::hpdsmt::test::read_file(file);
}

}  // namespace

TEST(HmtFile, RoundTripIsBitExact) {
  const fs::path dir = scratch("round_trip");
  const MultiTriangulation mt = sample_mt();
  write_hmt(mt, dir / "a.hmt");
  const MultiTriangulation back = read_hmt(dir / "a.hmt");
  EXPECT_TRUE(identical(mt, back));
  EXPECT_TRUE(same_bits(back.nodes[0].alpha, mt.nodes[0].alpha));  // the NaN payload survived
  EXPECT_TRUE(std::signbit(back.samples[0].v));
  EXPECT_EQ(back.samples[1].radius, std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(back.metadata_json, R"({"seed":1})");
  // Writing what was read gives the same bytes: the format is deterministic.
  write_hmt(back, dir / "b.hmt");
  EXPECT_EQ(::hpdsmt::test::read_file(dir / "a.hmt"), ::hpdsmt::test::read_file(dir / "b.hmt"));
}

TEST(HmtFile, MinimalMtAndUnicodeMetadataRoundTrip) {
  const fs::path dir = scratch("minimal");
  MultiTriangulation mt;
  mt.nodes.resize(2);
  for (MtNode& node : mt.nodes) node.sample = MultiTriangulation::invalid;
  write_hmt(mt, dir / "empty.hmt");
  EXPECT_TRUE(identical(mt, read_hmt(dir / "empty.hmt")));

  mt = sample_mt();
  mt.metadata_json = "{\"name\":\"caf\xC3\xA9 \xE2\x9C\x93 \xF0\x9F\x98\x80\"}";
  write_hmt(mt, dir / "unicode.hmt");
  EXPECT_EQ(read_hmt(dir / "unicode.hmt").metadata_json, mt.metadata_json);
}

TEST(HmtFile, LayoutMatchesTheDocumentation) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926U);  // the check value of CRC-32/ISO-HDLC
  const std::string bytes = sample_file_bytes(scratch("layout"));
  ASSERT_GE(bytes.size(), 220U);
  EXPECT_EQ(bytes.substr(0, 8), std::string("HPDSMT\r\n"));
  EXPECT_EQ(get32(bytes, 8), hmt_format_version);
  EXPECT_EQ(bytes.substr(12, 4), std::string("\x04\x03\x02\x01"));
  EXPECT_EQ(get32(bytes, 16), 6U);
  EXPECT_EQ(get32(bytes, 20), 0U);
  const std::size_t header = header_size(bytes);
  EXPECT_EQ(header, 220U);
  EXPECT_EQ(get32(bytes, header - 4), crc32(std::string_view(bytes).substr(0, header - 4)));
  const std::uint32_t element_sizes[6] = {72, 20, 32, 16, 4, 1};
  const std::uint64_t counts[6] = {6, 12, 4, 4, 12, 10};
  std::uint64_t offset = header;
  for (std::size_t j = 0; j < 6; ++j) {
    const std::size_t e = entry_at(j);
    EXPECT_EQ(get32(bytes, e), j + 1);
    EXPECT_EQ(get32(bytes, e + 4), 0U);
    EXPECT_EQ(get64(bytes, e + 8), offset);
    EXPECT_EQ(get64(bytes, e + 16), counts[j] * element_sizes[j]);
    EXPECT_EQ(get32(bytes, e + 24), crc32(std::string_view(bytes).substr(offset, get64(bytes, e + 16))));
    EXPECT_EQ(get32(bytes, e + 28), element_sizes[j]);
    offset += get64(bytes, e + 16);
  }
  EXPECT_EQ(offset, bytes.size());
  // Spot checks of the records: sample 0's x = 1.0, triangle 8 = (0, 2, 1, creator 1, destroyer 3).
  const std::size_t samples_at = header;
  EXPECT_EQ(get64(bytes, samples_at), 0x3FF0000000000000ULL);
  EXPECT_EQ(get32(bytes, samples_at + 24), 10U);  // face
  EXPECT_EQ(get32(bytes, samples_at + 44), 1U);   // level
  const std::size_t triangle8 = header + 6 * 72 + 8 * 20;
  EXPECT_EQ(get32(bytes, triangle8 + 4), 2U);
  EXPECT_EQ(get32(bytes, triangle8 + 12), 1U);
  EXPECT_EQ(get32(bytes, triangle8 + 16), 3U);
  EXPECT_EQ(bytes.substr(bytes.size() - 10), R"({"seed":1})");
}

TEST(HmtFile, EveryFlippedByteIsRefused) {
  const fs::path dir = scratch("flip");
  const std::string good = sample_file_bytes(dir);
  const MultiTriangulation original = sample_mt();
  const fs::path file = dir / "flipped.hmt";
  const auto check = [&](std::size_t at, unsigned char mask) {
    std::string bad = good;
    bad[at] = static_cast<char>(static_cast<unsigned char>(bad[at]) ^ mask);
    ::hpdsmt::test::write_file(file, bad);
    try {
      const MultiTriangulation mt = read_hmt(file);
      ADD_FAILURE() << "byte " << at << " xor " << int{mask} << " was accepted"
                    << (identical(mt, original) ? " (same data)" : " WITH DIFFERENT DATA");
    } catch (const IoError& e) {
      EXPECT_HAS(e.what(), file.string());
    }
  };
  for (std::size_t at = 0; at < good.size(); ++at) check(at, 0xFF);
  std::mt19937 random(20240611);
  for (int i = 0; i < 400; ++i) {
    check(std::uniform_int_distribution<std::size_t>(0, good.size() - 1)(random),
          static_cast<unsigned char>(1U << std::uniform_int_distribution<int>(0, 7)(random)));
  }
}

TEST(HmtFile, EveryTruncationIsRefused) {
  const fs::path dir = scratch("truncate");
  const std::string good = sample_file_bytes(dir);
  const fs::path file = dir / "short.hmt";
  for (std::size_t n = 0; n < good.size(); ++n) {
    const std::string message = read_error(file, std::string_view(good).substr(0, n));
    EXPECT_HAS(message, file.string());
  }
  EXPECT_HAS(read_error(file, ""), "truncated");
  EXPECT_HAS(read_error(file, std::string_view(good).substr(0, 100)), "truncated");
  EXPECT_HAS(read_error(file, std::string_view(good).substr(0, good.size() - 1)), "past the end of the file");
}

TEST(HmtFile, NewerVersionIsNamed) {
  const fs::path dir = scratch("version");
  std::string bytes = sample_file_bytes(dir);
  set32(bytes, 8, 2);
  const fs::path file = dir / "future.hmt";
  std::string message = read_error(file, bytes);
  EXPECT_HAS(message, file.string());
  EXPECT_HAS(message, "written by a newer hpdsmt (format version 2, this build reads up to 1)");
  reseal_header(bytes);
  EXPECT_HAS(read_error(file, bytes), "newer hpdsmt");
  set32(bytes, 8, 0);
  reseal_header(bytes);
  EXPECT_HAS(read_error(file, bytes), "invalid format version 0");
}

TEST(HmtFile, WrongMagicIsNotAnHmtFile) {
  const fs::path dir = scratch("magic");
  const std::string good = sample_file_bytes(dir);
  const fs::path file = dir / "other.hmt";
  std::string bytes = good;
  bytes[0] = 'X';
  EXPECT_HAS(read_error(file, bytes), "not an .hmt file");
  EXPECT_HAS(read_error(file, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "not an .hmt file");
  // A text-mode copy turns "\r\n" into "\n".
  bytes = good;
  bytes.erase(6, 1);
  EXPECT_HAS(read_error(file, bytes), "text mode");
  EXPECT_THROW((void)read_hmt(dir / "missing.hmt"), IoError);
}

TEST(HmtFile, BigEndianFileIsRefused) {
  const fs::path dir = scratch("endian");
  std::string bytes = sample_file_bytes(dir);
  bytes.replace(12, 4, "\x01\x02\x03\x04");
  const std::string message = read_error(dir / "be.hmt", bytes);
  EXPECT_HAS(message, "big-endian file, not supported");
  EXPECT_HAS(message, "byte 12");
}

TEST(HmtFile, HugeSizesAreRefusedBeforeAllocating) {
  const fs::path dir = scratch("huge");
  const std::string good = sample_file_bytes(dir);
  const fs::path file = dir / "huge.hmt";
  std::string bytes = good;
  set64(bytes, entry_at(0) + 16, std::uint64_t{1} << 40);
  reseal_header(bytes);
  EXPECT_HAS(read_error(file, bytes), "past the end of the file");
  // Offset + size overflowing 64 bits must not wrap around.
  bytes = good;
  set64(bytes, entry_at(1) + 8, ~std::uint64_t{0} - 10);
  set64(bytes, entry_at(1) + 16, 40);
  reseal_header(bytes);
  EXPECT_HAS(read_error(file, bytes), "past the end of the file");
  bytes = good;
  set64(bytes, entry_at(1) + 16, ~std::uint64_t{0} - 19);  // a multiple of 20
  reseal_header(bytes);
  EXPECT_HAS(read_error(file, bytes), "past the end of the file");
  // A section count whose table cannot fit in the file.
  bytes = good;
  set32(bytes, 16, 0xFFFFFFFFU);
  EXPECT_HAS(read_error(file, bytes), "truncated file");
}

TEST(HmtFile, BadSectionTablesAreRefused) {
  const fs::path dir = scratch("table");
  const std::string good = sample_file_bytes(dir);
  const fs::path file = dir / "table.hmt";
  const auto patched = [&](std::size_t at, std::uint64_t value, int n) {
    std::string bytes = good;
    set_le(bytes, at, value, n);
    reseal_header(bytes);
    return read_error(file, bytes);
  };
  EXPECT_HAS(patched(entry_at(1) + 16, 239, 8), "not a multiple of its element size 20");
  EXPECT_HAS(patched(entry_at(2) + 8, get64(good, entry_at(1) + 8) + 20, 8), "overlap");
  EXPECT_HAS(patched(entry_at(0) + 8, 100, 8), "inside the header");
  EXPECT_HAS(patched(entry_at(3), 99, 4), "missing mandatory section 'arcs'");
  EXPECT_HAS(patched(entry_at(3), 3, 4), "second section 'nodes'");
  EXPECT_HAS(patched(entry_at(2) + 28, 40, 4), "element size 40");
  EXPECT_HAS(patched(entry_at(2) + 4, 1, 4), "reserved");
  EXPECT_HAS(patched(20, 1, 4), "unknown flags");
  EXPECT_HAS(patched(entry_at(4) + 24, get32(good, entry_at(4) + 24) ^ 1U, 4),
             "checksum mismatch in section 'arc_triangles'");
  std::string bytes = good;
  bytes[header_size(good) - 1] ^= 1;
  EXPECT_HAS(read_error(file, bytes), "header checksum mismatch");
  bytes = good;
  bytes[header_size(good) + 5] ^= 1;
  EXPECT_HAS(read_error(file, bytes), "checksum mismatch in section 'samples'");
}

TEST(HmtFile, SemanticErrorsAreRefusedWithTheirOffset) {
  const fs::path dir = scratch("semantic");
  const Image good = Image::parse(sample_file_bytes(dir));
  const fs::path file = dir / "semantic.hmt";
  const auto with = [&](std::uint32_t id, std::size_t at, std::uint32_t value) {
    Image image = good;
    std::string& data = image.section(id).data;
    set32(data, at, value);
    return read_error(file, image.serialize());
  };
  const std::size_t triangles_at = 220 + 6 * 72;
  std::string message = with(kTriangles, 3 * 20 + 2 * 4, 6);
  EXPECT_HAS(message, "triangle 3 vertex 2 is sample 6, but there are only 6 samples");
  EXPECT_HAS(message, "byte " + std::to_string(triangles_at + 3 * 20 + 2 * 4));
  EXPECT_HAS(with(kTriangles, 5 * 20 + 12, 4), "triangle 5 creator is node 4");
  EXPECT_HAS(with(kTriangles, 5 * 20 + 16, 99), "triangle 5 destroyer is node 99");
  EXPECT_HAS(with(kNodes, 1 * 32, 6), "node 1 removes sample 6");
  EXPECT_HAS(with(kArcs, 2 * 16 + 4, 4), "arc 2 goes from node 1 to node 4");
  EXPECT_HAS(with(kArcs, 0, 7), "arc 0 goes from node 7");
  EXPECT_HAS(with(kArcs, 3 * 16 + 8, 11), "arc_triangles [11, 13), but there are only 12");
  EXPECT_HAS(with(kArcs, 3 * 16 + 12, 0xFFFFFFFFU), "but there are only 12");
  EXPECT_HAS(with(kArcTriangles, 0, 12), "arc_triangles[0] is triangle 12, but there are only 12 triangles");

  Image image = good;
  image.section(kNodes).data.resize(32);
  EXPECT_HAS(read_error(file, image.serialize()), "at least a root and a drain");
  image.section(kNodes).data.clear();
  EXPECT_HAS(read_error(file, image.serialize()), "has 0 node(s)");

  for (const char* bad : {"{\"a\":\"\xC3(\"}", "\xC0\xAF", "\xED\xA0\x80", "\xF4\x90\x80\x80", "\xE2\x9C", "\xFF"}) {
    image = good;
    image.section(kMetadata).data = bad;
    EXPECT_HAS(read_error(file, image.serialize()), "not valid UTF-8") << " for metadata " << bad;
  }
}

TEST(HmtFile, UnknownSectionsAreSkippedButChecked) {
  const fs::path dir = scratch("unknown");
  const Image good = Image::parse(sample_file_bytes(dir));
  const fs::path file = dir / "future.hmt";
  Image image = good;
  image.sections.insert(image.sections.begin() + 2, Image::Section{77, 2, "future"});
  image.sections.push_back(Image::Section{1000, 4096, ""});
  ::hpdsmt::test::write_file(file, image.serialize());
  EXPECT_TRUE(identical(read_hmt(file), sample_mt()));

  std::string bytes = image.serialize();
  bytes[header_size(bytes) + 6 * 72 + 12 * 20] ^= 0x20;  // inside "future"
  EXPECT_HAS(read_error(file, bytes), "checksum mismatch in section with unknown id 77");

  image.section(77).element_size = 4;  // 6 bytes are not whole 4-byte elements
  EXPECT_HAS(read_error(file, image.serialize()), "not a multiple");
  image.section(77).element_size = 0;
  EXPECT_HAS(read_error(file, image.serialize()), "element size 0");
}

TEST(HmtFile, UnusedBytesMustBeZero) {
  const fs::path dir = scratch("padding");
  const Image image = Image::parse(sample_file_bytes(dir));
  const fs::path file = dir / "padded.hmt";
  std::string bytes = image.serialize(8);
  ::hpdsmt::test::write_file(file, bytes);
  EXPECT_TRUE(identical(read_hmt(file), sample_mt()));
  bytes[header_size(bytes) + 3] = 1;
  EXPECT_HAS(read_error(file, bytes), "outside every section is not zero");
  bytes = image.serialize() + std::string(5, '\0') + "x";
  EXPECT_HAS(read_error(file, bytes), "byte " + std::to_string(bytes.size() - 1));
}

TEST(HmtFile, WriterRefusesWhatTheReaderWould) {
  const fs::path dir = scratch("refuse");
  const fs::path file = dir / "bad.hmt";
  MultiTriangulation mt = sample_mt();
  mt.triangles[2].vertices[1] = 6;
  EXPECT_THROW(write_hmt(mt, file), InvalidArgument);
  mt = sample_mt();
  mt.nodes.resize(1);
  EXPECT_THROW(write_hmt(mt, file), InvalidArgument);
  mt = sample_mt();
  mt.metadata_json = "\xC3";
  EXPECT_THROW(write_hmt(mt, file), InvalidArgument);
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(HmtFile, WriteIntoMissingFolderThrowsAndLeavesNothing) {
  const fs::path dir = scratch("missing_folder");
  const fs::path file = dir / "no" / "such" / "folder" / "a.hmt";
  try {
    write_hmt(sample_mt(), file);
    ADD_FAILURE() << "no exception";
  } catch (const IoError& e) {
    EXPECT_HAS(e.what(), file.string());
  }
  EXPECT_FALSE(fs::exists(dir / "no"));
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(HmtFile, WriteReplacesAnExistingFileAtomically) {
  const fs::path dir = scratch("replace");
  const fs::path file = dir / "a.hmt";
  ::hpdsmt::test::write_file(file, std::string(100000, 'x'));
  write_hmt(sample_mt(), file);
  EXPECT_TRUE(identical(read_hmt(file), sample_mt()));
  MultiTriangulation other = sample_mt();
  other.metadata_json = R"({"seed":2})";
  write_hmt(other, file);
  EXPECT_EQ(read_hmt(file).metadata_json, other.metadata_json);
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "a.hmt") << "left behind: " << entry.path();
  }
  EXPECT_EQ(files, 1U);
}
