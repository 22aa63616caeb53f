// SPDX-License-Identifier: GPL-3.0-or-later
#include "io/io_util.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <limits>
#include <random>
#include <utility>

#include "hpdsmt/mesh/exceptions.h"

namespace hpdsmt::io_detail {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t input_buffer_size = std::size_t{1} << 18;
constexpr std::size_t output_buffer_size = std::size_t{1} << 18;
// A longer line is certainly not mesh data; refusing it bounds the memory a hostile file
// without newlines can make us use.
constexpr std::size_t max_line_length = std::size_t{1} << 26;

std::string error_text(int error_number) {
  return std::generic_category().message(error_number);
}

int seek_file(std::FILE* file, std::uint64_t offset) {
#if defined(_WIN32)
  return _fseeki64(file, static_cast<long long>(offset), SEEK_SET);
#else
  return fseeko(file, static_cast<off_t>(offset), SEEK_SET);
#endif
}

// from_chars reports numbers beyond the double range as errors; other readers turn them into
// infinity (overflow) or zero (underflow). Estimate which one by the decimal exponent, so an
// overflow is then refused as "not a finite number" and an underflow reads as zero.
double out_of_range_value(std::string_view t) {
  bool negative = false;
  std::size_t i = 0;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) negative = t[i++] == '-';
  std::int64_t magnitude = 0;  // decimal exponent of the leading digit, without the 'e' part
  bool seen_nonzero = false;
  bool after_point = false;
  std::int64_t zeros_after_point = 0;
  std::int64_t integer_digits = 0;
  for (; i < t.size() && t[i] != 'e' && t[i] != 'E'; ++i) {
    if (t[i] == '.') {
      after_point = true;
    } else if (!after_point) {
      if (t[i] != '0' || seen_nonzero) ++integer_digits;
      if (t[i] != '0') seen_nonzero = true;
    } else if (!seen_nonzero) {
      if (t[i] == '0') {
        ++zeros_after_point;
      } else {
        seen_nonzero = true;
      }
    }
  }
  magnitude = integer_digits > 0 ? integer_digits - 1 : -(zeros_after_point + 1);
  std::int64_t exponent = 0;
  if (i < t.size()) {
    std::string_view e = t.substr(i + 1);
    if (!e.empty() && e.front() == '+') e.remove_prefix(1);
    const auto res = std::from_chars(e.data(), e.data() + e.size(), exponent);
    if (res.ec == std::errc::result_out_of_range) exponent = e.front() == '-' ? -100000 : 100000;
  }
  const bool overflow = magnitude + std::clamp<std::int64_t>(exponent, -100000, 100000) > 0;
  const double value = overflow ? std::numeric_limits<double>::infinity() : 0.0;
  return negative ? -value : value;
}

}  // namespace

std::string quoted_text(std::string_view text) {
  constexpr std::size_t max_shown = 40;
  static constexpr char hex_digits[] = "0123456789abcdef";
  std::string out = "'";
  for (std::size_t i = 0; i < text.size() && i < max_shown; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\' && c != '\'') {
      out.push_back(static_cast<char>(c));
    } else {
      out += "\\x";
      out.push_back(hex_digits[c >> 4]);
      out.push_back(hex_digits[c & 15]);
    }
  }
  if (text.size() > max_shown) out += "...";
  out.push_back('\'');
  return out;
}

void throw_io(const std::string& message) { throw IoError(message); }

bool parse_double(std::string_view token, double& value) {
  const char* begin = token.data();
  const char* end = begin + token.size();
  if (begin != end && *begin == '+') {
    ++begin;
    if (begin != end && *begin == '-') return false;
  }
  if (begin == end) return false;
  const auto res = std::from_chars(begin, end, value);
  if (res.ptr != end) return false;
  if (res.ec == std::errc::result_out_of_range) {
    value = out_of_range_value(token);
    return true;
  }
  return res.ec == std::errc();
}

bool parse_int(std::string_view token, std::int64_t& value) {
  const char* begin = token.data();
  const char* end = begin + token.size();
  if (begin != end && *begin == '+') {
    ++begin;
    if (begin != end && *begin == '-') return false;
  }
  if (begin == end) return false;
  const auto res = std::from_chars(begin, end, value);
  return res.ec == std::errc() && res.ptr == end;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------

InputFile::InputFile(const fs::path& path) : path_(path), name_(path.string()) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec) fail(str_cat("cannot open: ", ec.message()));
  if (fs::is_directory(status)) fail("cannot open: is a directory");
  if (!fs::is_regular_file(status)) fail("cannot open: not a regular file");
  size_ = fs::file_size(path, ec);
  if (ec) fail(str_cat("cannot open: ", ec.message()));
  file_ = std::fopen(path.string().c_str(), "rb");
  if (file_ == nullptr) fail(str_cat("cannot open: ", error_text(errno)));
  buffer_.resize(input_buffer_size);
}

InputFile::~InputFile() {
  if (file_ != nullptr) std::fclose(file_);
}

bool InputFile::refill() {
  const std::size_t keep = end_ - pos_;
  if (pos_ > 0) {
    if (keep > 0) std::memmove(buffer_.data(), buffer_.data() + pos_, keep);
    buffer_start_ += pos_;
    pos_ = 0;
    end_ = keep;
  }
  if (end_ == buffer_.size()) return false;
  const std::size_t got = std::fread(buffer_.data() + end_, 1, buffer_.size() - end_, file_);
  if (got == 0) {
    if (std::ferror(file_) != 0) fail_byte(offset(), "read error");
    return false;
  }
  end_ += got;
  return true;
}

void InputFile::tidy_line(std::string_view& line) const {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  // Editors on Windows start text files with a UTF-8 byte order mark.
  if (line_ == 1 && line.starts_with("\xEF\xBB\xBF")) line.remove_prefix(3);
}

bool InputFile::next_line(std::string_view& line) {
  long_line_.clear();
  bool partial = false;
  for (;;) {
    const char* begin = buffer_.data() + pos_;
    const std::size_t available = end_ - pos_;
    const void* newline = available > 0 ? std::memchr(begin, '\n', available) : nullptr;
    if (newline != nullptr) {
      const auto length = static_cast<std::size_t>(static_cast<const char*>(newline) - begin);
      pos_ += length + 1;
      ++line_;
      if (partial) {
        long_line_.append(begin, length);
        line = long_line_;
      } else {
        line = std::string_view(begin, length);
      }
      tidy_line(line);
      return true;
    }
    if (available > 0) {
      if (long_line_.size() + available > max_line_length) fail_line(line_ + 1, "line longer than 64 MiB");
      long_line_.append(begin, available);
      partial = true;
      pos_ = end_;
    }
    if (!refill()) {
      if (!partial) return false;
      ++line_;
      line = long_line_;
      tidy_line(line);
      return true;
    }
  }
}

bool InputFile::read_slow(void* destination, std::size_t n) {
  auto* out = static_cast<unsigned char*>(destination);
  while (n > 0) {
    const std::size_t available = end_ - pos_;
    if (available == 0) {
      if (!refill()) return false;
      continue;
    }
    const std::size_t k = std::min(available, n);
    std::memcpy(out, buffer_.data() + pos_, k);
    pos_ += k;
    out += k;
    n -= k;
  }
  return true;
}

bool InputFile::skip(std::uint64_t n) {
  while (n > 0) {
    const std::size_t available = end_ - pos_;
    if (available == 0) {
      if (!refill()) return false;
      continue;
    }
    const auto k = static_cast<std::size_t>(std::min<std::uint64_t>(available, n));
    pos_ += k;
    n -= k;
  }
  return true;
}

bool InputFile::at_end() {
  return pos_ == end_ && !refill();
}

std::string_view InputFile::peek(std::size_t n) {
  n = std::min<std::size_t>(n, 4096);
  while (end_ - pos_ < n) {
    if (!refill()) break;
  }
  return {buffer_.data() + pos_, std::min(n, end_ - pos_)};
}

void InputFile::seek(std::uint64_t offset) {
  if (seek_file(file_, offset) != 0) fail_byte(offset, str_cat("cannot seek: ", error_text(errno)));
  buffer_start_ = offset;
  pos_ = 0;
  end_ = 0;
}

void InputFile::fail(std::string_view what) const {
  throw_io(str_cat(name_, ": ", what));
}

void InputFile::fail_line(std::uint64_t line, std::string_view what) const {
  throw_io(str_cat(name_, ":", line, ": ", what));
}

void InputFile::fail_byte(std::uint64_t byte, std::string_view what) const {
  throw_io(str_cat(name_, ": byte ", byte, ": ", what));
}

// ---------------------------------------------------------------------------------------------

OutputFile::OutputFile(fs::path target) : target_(std::move(target)) {
  static std::atomic<std::uint64_t> counter{0};
  std::uint64_t seed =
      static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  try {
    std::random_device device;
    seed ^= (std::uint64_t{device()} << 32) | device();
  } catch (const std::exception&) {
    // No entropy source: the clock and counter still make collisions unlikely, and "wbx"
    // below refuses to reuse an existing name anyway.
  }
  static constexpr char hex_digits[] = "0123456789abcdef";
  for (int attempt = 0; attempt < 32 && file_ == nullptr; ++attempt) {
    std::uint64_t tag = seed + 0x9E3779B97F4A7C15ull * (counter.fetch_add(1) + 1);
    tag ^= tag >> 29;
    std::string suffix = ".tmp-";
    for (int i = 0; i < 8; ++i) suffix.push_back(hex_digits[(tag >> (4 * i)) & 15]);
    temp_ = target_;
    temp_ += suffix;
    // "x": never truncate a file that happens to have the name.
    file_ = std::fopen(temp_.string().c_str(), "wbx");
    if (file_ == nullptr && errno != EEXIST) {
      const int error_number = errno;
      temp_.clear();
      fail("cannot create the temporary file next to it", error_number);
    }
  }
  if (file_ == nullptr) {
    temp_.clear();
    fail("cannot create the temporary file next to it", EEXIST);
  }
  buffer_.resize(output_buffer_size);
}

OutputFile::~OutputFile() {
  discard();
}

void OutputFile::discard() noexcept {
  if (file_ != nullptr) {
    std::fclose(file_);
    file_ = nullptr;
  }
  if (!temp_.empty()) {
    std::error_code ec;
    fs::remove(temp_, ec);
    temp_.clear();
  }
}

void OutputFile::fail(std::string_view what, int error_number) {
  discard();
  throw_io(str_cat(target_.string(), ": ", what, ": ", error_text(error_number)));
}

void OutputFile::flush_buffer() {
  if (used_ == 0) return;
  if (std::fwrite(buffer_.data(), 1, used_, file_) != used_) fail("write failed", errno);
  used_ = 0;
}

void OutputFile::write_slow(const void* bytes, std::size_t n) {
  flush_buffer();
  if (n >= buffer_.size()) {
    if (std::fwrite(bytes, 1, n, file_) != n) fail("write failed", errno);
    return;
  }
  std::memcpy(buffer_.data(), bytes, n);
  used_ = n;
}

void OutputFile::commit() {
  flush_buffer();
  if (std::fflush(file_) != 0) fail("write failed", errno);
  std::FILE* file = std::exchange(file_, nullptr);
  if (std::fclose(file) != 0) fail("write failed", errno);
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) fail("cannot rename the temporary file over it", ec.value());
  temp_.clear();
}

}  // namespace hpdsmt::io_detail
