#include "io/text_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstring>

#include "mrpp/core/error.hpp"
#include "mrpp/core/text.hpp"
#include "mrpp/io/files.hpp"

namespace mrpp::io::detail {

namespace {

// How much text a reader goes through between two progress reports.
constexpr std::size_t kProgressBytes = std::size_t{1} << 20;

// A mapped file cut short by another program while it is read faults (SIGBUS) on the pages past
// its new end. Instead of a crash: one error line naming the file, exit status 2, nothing
// written, as for any bad map. Faults elsewhere go to the handler that was there before.
std::atomic<const char*> g_mapped_base{nullptr};
std::atomic<std::size_t> g_mapped_bytes{0};
char g_mapped_name[512];
std::size_t g_mapped_name_length = 0;
struct sigaction g_previous_bus_action {};

void write_all(const char* text, std::size_t length) {
  while (length > 0) {
    const ssize_t n = ::write(STDERR_FILENO, text, length);
    if (n <= 0) return;
    text += n;
    length -= static_cast<std::size_t>(n);
  }
}

extern "C" void on_bus_error(int, siginfo_t* info, void*) {
  const char* base = g_mapped_base.load();
  const auto* at = static_cast<const char*>(info->si_addr);
  if (base != nullptr && at >= base && at < base + g_mapped_bytes.load()) {
    static const char kPrefix[] = "mrpp: ";
    static const char kReason[] = ": map file cut short by another program while it was read\n";
    write_all(kPrefix, sizeof kPrefix - 1);
    write_all(g_mapped_name, g_mapped_name_length);
    write_all(kReason, sizeof kReason - 1);
    files::remove_temporaries_in_progress();  // nothing half-written is left behind
    ::_exit(2);
  }
  // Not a fault in the mapped text: the previous action takes it when the access is retried.
  ::sigaction(SIGBUS, &g_previous_bus_action, nullptr);
}

void watch_mapping(const char* base, std::size_t bytes, const std::filesystem::path& file) {
  static const bool installed = [] {
    struct sigaction action {};
    action.sa_sigaction = on_bus_error;
    action.sa_flags = SA_SIGINFO;
    sigemptyset(&action.sa_mask);
    return ::sigaction(SIGBUS, &action, &g_previous_bus_action) == 0;
  }();
  if (!installed) return;
  g_mapped_base.store(nullptr);
  const std::string name = file.string();
  g_mapped_name_length = std::min(name.size(), sizeof g_mapped_name);
  std::memcpy(g_mapped_name, name.data(), g_mapped_name_length);
  g_mapped_bytes.store(bytes);
  g_mapped_base.store(base);
}

void unwatch_mapping(const char* base) {
  const char* expected = base;
  g_mapped_base.compare_exchange_strong(expected, nullptr);
}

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
          watch_mapping(static_cast<const char*>(p), bytes, file);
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
  if (mapped_ != nullptr) {
    unwatch_mapping(static_cast<const char*>(mapped_));
    ::munmap(mapped_, mapped_bytes_);
  }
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
