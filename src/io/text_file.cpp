#include "io/text_file.hpp"

#include <fmt/format.h>

#include "mrpp/core/error.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/io/files.hpp"

namespace mrpp::io::detail {

std::string read_text_file(const std::filesystem::path& file) {
  try {
    return files::read_file(file, "map file");
  } catch (const files::FileError& e) {
    throw MapError(file.string(), e.reason());
  }
}

void check_text(std::string_view text, const std::string& source) {
  if (const auto fault = text::find_text_fault(text)) {
    throw MapError(source, fmt::format("line {}, column {}: {} (a map file must be UTF-8 text)",
                                       fault->line, fault->column, fault->what));
  }
}

}  // namespace mrpp::io::detail
