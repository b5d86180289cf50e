#include "core/input_file.hpp"

#include <system_error>

#include "core/error.hpp"

namespace granpen {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kBom = "\xEF\xBB\xBF";

std::string type_name(fs::file_type type) {
  switch (type) {
    case fs::file_type::directory: return "a directory";
    case fs::file_type::fifo: return "a FIFO";
    case fs::file_type::character: return "a character device";
    case fs::file_type::block: return "a block device";
    case fs::file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}

[[noreturn]] void too_large(const std::string& source, std::string_view what,
                            std::uintmax_t limit) {
  throw FileError(std::string(what) + " '" + source + "' is larger than the limit of " +
                  describe_bytes(limit) + " for a " + std::string(what));
}

}  // namespace

std::string describe_bytes(std::uintmax_t bytes) {
  constexpr std::uintmax_t kKiB = 1024;
  for (auto [unit, size] : {std::pair{"GiB", kKiB * kKiB * kKiB}, std::pair{"MiB", kKiB * kKiB},
                            std::pair{"KiB", kKiB}})
    if (bytes >= size && bytes % size == 0) return std::to_string(bytes / size) + " " + unit;
  return std::to_string(bytes) + " bytes";
}

void check_input_file(const fs::path& path, std::uintmax_t limit, std::string_view what) {
  const std::string source = path.string();
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found)
    throw FileError(std::string(what) + " '" + source + "' not found");
  if (ec) throw FileError("cannot read " + std::string(what) + " '" + source + "': " + ec.message());
  if (st.type() != fs::file_type::regular)
    throw FileError(std::string(what) + " '" + source + "' is " + type_name(st.type()) +
                    ", not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw FileError("cannot read " + std::string(what) + " '" + source + "': " + ec.message());
  if (size > limit) too_large(source, what, limit);
}

std::string_view strip_bom(std::string_view text) {
  if (text.substr(0, kBom.size()) == kBom) text.remove_prefix(kBom.size());
  return text;
}

std::string read_input_bytes(const fs::path& path, std::uintmax_t limit, std::string_view what) {
  check_input_file(path, limit, what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot open " + std::string(what) + " '" + path.string() + "'");
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > limit) too_large(path.string(), what, limit);
  }
  if (in.bad()) throw FileError("cannot read " + std::string(what) + " '" + path.string() + "'");
  return text;
}

std::string read_input_text(const fs::path& path, std::uintmax_t limit, std::string_view what) {
  std::string text = read_input_bytes(path, limit, what);
  if (strip_bom(text).size() != text.size()) text.erase(0, kBom.size());
  return text;
}

LineReader::LineReader(const fs::path& path, std::uintmax_t limit, std::string_view what)
    : source_(path.string()), what_(what), limit_(limit) {
  check_input_file(path, limit, what);
  in_.open(path, std::ios::binary);
  if (!in_) throw FileError("cannot open " + std::string(what) + " '" + source_ + "'");
}

bool LineReader::next(std::string& line) {
  if (!std::getline(in_, line)) {
    if (in_.bad()) throw FileError("cannot read " + what_ + " '" + source_ + "'");
    return false;
  }
  bytes_ += line.size() + 1;
  if (bytes_ > limit_ + 1) too_large(source_, what_, limit_);
  if (line_number_++ == 0 && strip_bom(line).size() != line.size()) line.erase(0, kBom.size());
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

bool TextLines::next(std::string& line) {
  if (pos_ >= text_.size()) return false;
  const std::size_t nl = text_.find('\n', pos_);
  line.assign(text_.substr(pos_, nl == std::string_view::npos ? text_.npos : nl - pos_));
  if (!line.empty() && line.back() == '\r') line.pop_back();
  pos_ = nl == std::string_view::npos ? text_.size() : nl + 1;
  ++line_number_;
  return true;
}

}  // namespace granpen
