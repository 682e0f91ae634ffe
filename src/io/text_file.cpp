#include "io/text_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>

#include "mrpp/core/error.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/io/files.hpp"

namespace mrpp::io::detail {

namespace {

// How much text a reader goes through between two progress reports.
constexpr std::size_t kProgressBytes = std::size_t{1} << 20;

}  // namespace

std::string read_text_file(const std::filesystem::path& file) {
  try {
    return files::read_file(file, "map file");
  } catch (const files::FileError& e) {
    throw MapError(file.string(), e.reason());
  }
}

FileText::FileText(const std::filesystem::path& file) {
  // Only a regular file is opened here: opening a pipe twice would lose what its writer sent.
  struct stat st {};
  const auto mappable = [&st] {
    return S_ISREG(st.st_mode) && st.st_size > 0 &&
           static_cast<std::uint64_t>(st.st_size) <= files::kMaxInputBytes;
  };
  if (::stat(file.c_str(), &st) == 0 && mappable()) {
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
    if (fd >= 0) {
      if (::fstat(fd, &st) == 0 && mappable()) {
        const auto bytes = static_cast<std::size_t>(st.st_size);
        void* p = ::mmap(nullptr, bytes, PROT_READ, MAP_PRIVATE, fd, 0);
        if (p != MAP_FAILED) {
          mapped_ = p;
          mapped_bytes_ = bytes;
          ::madvise(p, bytes, MADV_SEQUENTIAL);
          text_ = std::string_view(static_cast<const char*>(p), bytes);
        }
      }
      ::close(fd);
    }
  }
  // Everything the mapping does not cover, errors included, the way every other file is read.
  if (mapped_ == nullptr) {
    owned_ = read_text_file(file);
    text_ = owned_;
  }
}

FileText::~FileText() {
  close();
}

void FileText::release_before(const char* p) {
  if (mapped_ == nullptr) return;
  const char* base = static_cast<const char*>(mapped_);
  if (p < base || p > base + mapped_bytes_) return;
  static const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  const std::size_t upto = static_cast<std::size_t>(p - base) / page * page;
  // A point behind the last one: a new pass through the text began at its start.
  if (upto < released_) released_ = 0;
  if (upto == released_) return;
  // A private read-only mapping of a file: the pages come back from the file if touched again.
  ::madvise(const_cast<char*>(base) + released_, upto - released_, MADV_DONTNEED);
  released_ = upto;
}

void FileText::close() {
  if (mapped_ != nullptr) ::munmap(mapped_, mapped_bytes_);
  mapped_ = nullptr;
  mapped_bytes_ = released_ = 0;
  owned_.clear();
  owned_.shrink_to_fit();
  text_ = {};
}

void check_text(std::string_view text, const std::string& source, const ReadProgress& progress) {
  int lines_before = 0;  // line breaks in the pieces already checked
  while (!text.empty()) {
    // Pieces end just after a line feed, so that lines and columns are counted as in one piece.
    std::size_t end = text.size();
    if (progress && text.size() > kProgressBytes) {
      const std::size_t lf = text.find('\n', kProgressBytes);
      if (lf != std::string_view::npos) end = lf + 1;
    }
    const std::string_view piece = text.substr(0, end);
    if (const auto fault = text::find_text_fault(piece)) {
      throw MapError(source, fmt::format("line {}, column {}: {} (a map file must be UTF-8 text)",
                                         fault->line + lines_before, fault->column, fault->what));
    }
    text.remove_prefix(end);
    if (!progress) break;
    if (!text.empty()) {
      lines_before += static_cast<int>(std::count(piece.begin(), piece.end(), '\n'));
    }
    progress(piece.data() + piece.size());
  }
}

}  // namespace mrpp::io::detail
