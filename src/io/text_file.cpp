#include "io/text_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "mrpp/core/error.hpp"

namespace mrpp::io::detail {

std::string read_text_file(const std::filesystem::path& file) {
  const std::string source = file.string();
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (status.type() == std::filesystem::file_type::not_found) {
    throw MapError(source, "cannot open map file: no such file");
  }
  if (status.type() == std::filesystem::file_type::directory) {
    throw MapError(source, "cannot read map file: it is a directory");
  }
  errno = 0;
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw MapError(source, std::string("cannot open map file: ") +
                               (err != 0 ? std::strerror(err) : "unknown error"));
  }
  std::string text;
  const auto size = std::filesystem::file_size(file, ec);
  if (!ec) text.reserve(static_cast<std::size_t>(size));
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw MapError(source, "cannot read map file: read error");
  return text;
}

}  // namespace mrpp::io::detail
