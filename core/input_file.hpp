#pragma once
// Every file granpen reads goes through here: a regular file (a directory, device or FIFO is
// refused), no larger than its limit, a UTF-8 byte-order mark dropped and CRLF line ends read
// as LF. Errors are FileErrors that name the file (and the limit).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace granpen {

/// Case, study and material files (TOML) and other small text inputs.
inline constexpr std::uintmax_t kMaxTextInputBytes = std::uintmax_t{64} << 20;  // 64 MiB
/// Data inputs read line by line: CSV curves, LIGGGHTS dumps and fix ave/time output.
inline constexpr std::uintmax_t kMaxDataInputBytes = std::uintmax_t{4} << 30;  // 4 GiB

/// "64 MiB", "4 GiB": a byte count for messages.
std::string describe_bytes(std::uintmax_t bytes);

/// Throws FileError unless `path` (symlinks followed) is an existing regular file of at most
/// `limit` bytes. `what` names the role in the message ("case file", "CSV file").
void check_input_file(const std::filesystem::path& path, std::uintmax_t limit,
                      std::string_view what = "input file");

/// `text` without a leading UTF-8 byte-order mark.
std::string_view strip_bom(std::string_view text);

/// The whole file as bytes (checked by check_input_file), for binary inputs. The limit is
/// enforced on the bytes read too.
std::string read_input_bytes(const std::filesystem::path& path, std::uintmax_t limit,
                             std::string_view what);

/// The whole file as text (read_input_bytes, BOM dropped).
std::string read_input_text(const std::filesystem::path& path,
                            std::uintmax_t limit = kMaxTextInputBytes,
                            std::string_view what = "input file");

/// A text file read line by line in bounded memory (one line at a time).
class LineReader {
 public:
  LineReader(const std::filesystem::path& path, std::uintmax_t limit = kMaxDataInputBytes,
             std::string_view what = "input file");

  /// The next line without its "\n" or "\r\n" (and without a BOM on the first); false at the end.
  bool next(std::string& line);
  /// The number of the line last returned by next() (1-based).
  [[nodiscard]] std::size_t line_number() const { return line_number_; }
  /// The path as given, for messages.
  [[nodiscard]] const std::string& source() const { return source_; }

 private:
  std::ifstream in_;
  std::string source_;
  std::string what_;
  std::uintmax_t limit_;
  std::uintmax_t bytes_ = 0;
  std::size_t line_number_ = 0;
};

/// The lines of a text in memory, with LineReader's interface (BOM and CRLF handled alike).
class TextLines {
 public:
  explicit TextLines(std::string_view text) : text_(strip_bom(text)) {}
  bool next(std::string& line);
  [[nodiscard]] std::size_t line_number() const { return line_number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_number_ = 0;
};

}  // namespace granpen
