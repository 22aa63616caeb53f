// SPDX-License-Identifier: GPL-3.0-or-later
// Internal helpers shared by the mesh readers and writers: a buffered input file that
// knows its size, byte offset and line number (so that every error can say where it
// happened), locale-free number parsing, byte-order conversion and an atomic output file.
#pragma once

#include <bit>
#include <charconv>
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

namespace hpdsmt::io_detail {

// ---------------------------------------------------------------------------------------------
// Message building without iostreams (whose number formatting depends on the global locale).

inline void append_piece(std::string& out, std::string_view s) {
  out.append(s);
}
inline void append_piece(std::string& out, const char* s) {
  out.append(s);
}
inline void append_piece(std::string& out, const std::string& s) {
  out.append(s);
}
inline void append_piece(std::string& out, char c) {
  out.push_back(c);
}
template <std::integral T>
requires(!std::same_as<T, char> && !std::same_as<T, bool>) void append_piece(std::string& out, T value) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, res.ptr);
}
inline void append_piece(std::string& out, double value) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, res.ptr);
}

template <class... Parts>
std::string str_cat(const Parts&... parts) {
  std::string out;
  (append_piece(out, parts), ...);
  return out;
}

/// `text` in single quotes, non-printable bytes escaped as \xNN and long text shortened, so
/// that a message quoting random bytes stays one readable line.
std::string quoted_text(std::string_view text);

/// Throws IoError(message).
[[noreturn]] void throw_io(const std::string& message);

// ---------------------------------------------------------------------------------------------
// Numbers.

/// Parses the whole token as a double (std::from_chars, plus an optional leading '+').
/// Accepts "nan" and "inf" so that callers can report them as non-finite rather than as
/// "not a number".
bool parse_double(std::string_view token, double& value);

/// Parses the whole token as a decimal integer (optional leading '+' or '-').
bool parse_int(std::string_view token, std::int64_t& value);

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

/// Splits a string into whitespace-separated tokens.
class Tokens {
 public:
  explicit Tokens(std::string_view text) : rest_(text) {}
  bool next(std::string_view& token) {
    std::size_t i = 0;
    while (i < rest_.size() && is_space(rest_[i])) ++i;
    if (i == rest_.size()) {
      rest_ = {};
      return false;
    }
    std::size_t j = i;
    while (j < rest_.size() && !is_space(rest_[j])) ++j;
    token = rest_.substr(i, j - i);
    rest_.remove_prefix(j);
    return true;
  }
  [[nodiscard]] std::string_view rest() const { return rest_; }

 private:
  std::string_view rest_;
};

/// The line without a '#' comment.
inline std::string_view strip_comment(std::string_view line) {
  const std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

inline bool is_blank(std::string_view text) {
  for (char c : text) {
    if (!is_space(c)) return false;
  }
  return true;
}

bool iequals(std::string_view a, std::string_view b);

// ---------------------------------------------------------------------------------------------
// Byte order. Values are copied with memcpy: file data has no alignment guarantee.

template <std::unsigned_integral T>
constexpr T byte_swap(T value) {
  T out = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out = static_cast<T>((out << 8) | (value & 0xFFu));
    value = static_cast<T>(value >> 8);
  }
  return out;
}

/// Loads a T stored with the given byte order.
template <class T>
T load(const unsigned char* bytes, bool big_endian) {
  static_assert(std::is_trivially_copyable_v<T>);
  constexpr std::size_t n = sizeof(T);
  using U = std::conditional_t<
      n == 1, std::uint8_t,
      std::conditional_t<n == 2, std::uint16_t, std::conditional_t<n == 4, std::uint32_t, std::uint64_t>>>;
  U raw;
  std::memcpy(&raw, bytes, n);
  if (big_endian != (std::endian::native == std::endian::big)) raw = byte_swap(raw);
  T value;
  std::memcpy(&value, &raw, n);
  return value;
}

/// Stores a T with the given byte order.
template <class T>
void store(unsigned char* bytes, T value, bool big_endian) {
  constexpr std::size_t n = sizeof(T);
  using U = std::conditional_t<
      n == 1, std::uint8_t,
      std::conditional_t<n == 2, std::uint16_t, std::conditional_t<n == 4, std::uint32_t, std::uint64_t>>>;
  U raw;
  std::memcpy(&raw, &value, n);
  if (big_endian != (std::endian::native == std::endian::big)) raw = byte_swap(raw);
  std::memcpy(bytes, &raw, n);
}

// ---------------------------------------------------------------------------------------------
// Input.

/// A read-only file with an own buffer. Text and binary reads can be mixed (PLY and binary
/// OFF have a text header followed by binary data); the byte offset and line number are
/// tracked for error messages.
class InputFile {
 public:
  explicit InputFile(const std::filesystem::path& path);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  /// The path as given by the caller, for messages.
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  /// Size when the file was opened: the bound used to refuse absurd counts before allocating.
  [[nodiscard]] std::uint64_t size() const { return size_; }
  /// Bytes consumed so far.
  [[nodiscard]] std::uint64_t offset() const { return buffer_start_ + pos_; }
  [[nodiscard]] std::uint64_t remaining() const { return offset() < size_ ? size_ - offset() : 0; }
  /// Number of the last line returned by next_line (1-based).
  [[nodiscard]] std::uint64_t line_number() const { return line_; }

  /// The next line without its '\n' (and a '\r' before it). The view is valid until the
  /// next call of any reading function. Returns false at the end of the file.
  bool next_line(std::string_view& line);

  /// Reads exactly n bytes; false (having consumed what was left) when the file is shorter.
  bool read(void* destination, std::size_t n) {
    if (end_ - pos_ >= n) {
      if (n != 0) std::memcpy(destination, buffer_.data() + pos_, n);
      pos_ += n;
      return true;
    }
    return read_slow(destination, n);
  }
  /// Skips exactly n bytes; false when the file is shorter.
  bool skip(std::uint64_t n);
  /// True when no byte is left.
  bool at_end();
  /// Up to n (<= 4096) bytes from the current position, without consuming them.
  std::string_view peek(std::size_t n);
  /// Moves to an absolute offset (used to scan a section twice); line numbers are not kept.
  void seek(std::uint64_t offset);

  [[noreturn]] void fail(std::string_view what) const;
  [[noreturn]] void fail_line(std::uint64_t line, std::string_view what) const;
  [[noreturn]] void fail_byte(std::uint64_t byte, std::string_view what) const;

 private:
  bool read_slow(void* destination, std::size_t n);
  /// Drops a '\r' before the newline and a byte order mark at the start of the file.
  void tidy_line(std::string_view& line) const;
  /// Keeps the unread bytes, reads more; false when nothing more could be read.
  bool refill();

  std::filesystem::path path_;
  std::string name_;
  std::FILE* file_ = nullptr;
  std::uint64_t size_ = 0;
  std::vector<char> buffer_;
  std::size_t pos_ = 0;
  std::size_t end_ = 0;
  std::uint64_t buffer_start_ = 0;  // file offset of buffer_[0]
  std::uint64_t line_ = 0;
  std::string long_line_;  // a line that straddles buffer refills
};

/// Reads whitespace-separated tokens across lines (ASCII PLY and STL are token streams).
class TokenReader {
 public:
  explicit TokenReader(InputFile& in) : in_(in) {}
  /// The next token; valid until the next call. False at the end of the file.
  bool next(std::string_view& token) {
    while (!tokens_.next(token)) {
      std::string_view line;
      if (!in_.next_line(line)) return false;
      tokens_ = Tokens(line);
      line_ = in_.line_number();
    }
    return true;
  }
  /// Drops what is left of the current line.
  void skip_line() { tokens_ = Tokens({}); }
  [[nodiscard]] std::uint64_t line() const { return line_; }
  /// Bytes not yet tokenized, including the rest of the current line.
  [[nodiscard]] std::uint64_t remaining() const { return in_.remaining() + tokens_.rest().size(); }
  [[noreturn]] void fail(std::string_view what) const { in_.fail_line(line_, what); }

 private:
  InputFile& in_;
  Tokens tokens_{{}};
  std::uint64_t line_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Output.

/// Writes `target` atomically: the data goes to a temporary file `NAME.tmp-XXXXXXXX` in the
/// same folder, which commit() renames over the target. When anything fails, or when the
/// object is destroyed before commit(), the temporary is removed, so a reader of `target`
/// sees either the old file or the complete new one.
class OutputFile {
 public:
  explicit OutputFile(std::filesystem::path target);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void write(std::string_view bytes) { write(bytes.data(), bytes.size()); }
  void write(const void* bytes, std::size_t n) {
    if (buffer_.size() - used_ >= n) {
      if (n != 0) std::memcpy(buffer_.data() + used_, bytes, n);
      used_ += n;
      return;
    }
    write_slow(bytes, n);
  }
  /// Room for n bytes at the end of the buffer (n <= 4096); call advance(k) after filling k.
  char* reserve(std::size_t n) {
    if (buffer_.size() - used_ < n) flush_buffer();
    return buffer_.data() + used_;
  }
  void advance(std::size_t n) { used_ += n; }
  void commit();

 private:
  void write_slow(const void* bytes, std::size_t n);
  void flush_buffer();
  [[noreturn]] void fail(std::string_view what, int error_number);
  void discard() noexcept;

  std::filesystem::path target_;
  std::filesystem::path temp_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
};

/// Appends the shortest decimal text that reads back as exactly `value`.
inline void append_double(OutputFile& out, double value) {
  char* p = out.reserve(32);
  const auto res = std::to_chars(p, p + 32, value);
  out.advance(static_cast<std::size_t>(res.ptr - p));
}
template <std::integral T>
void append_integer(OutputFile& out, T value) {
  char* p = out.reserve(24);
  const auto res = std::to_chars(p, p + 24, value);
  out.advance(static_cast<std::size_t>(res.ptr - p));
}

}  // namespace hpdsmt::io_detail
