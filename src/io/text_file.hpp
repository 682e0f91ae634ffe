#pragma once
// Whole-file reads for the map readers, with MapError messages that name the file.

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace mrpp::io::detail {

/// The bytes of `file` (files::read_file). Throws MapError naming the file if it is missing, a
/// directory, or unreadable.
std::string read_text_file(const std::filesystem::path& file);

/// A map file's text for one read through it. A regular, non-empty file is mapped read-only, so
/// that the pages a reader has passed can be given back to the system (release_before): the text
/// was the largest part of the tmap2 reader's peak memory. Touching a released page again reads it
/// in again from the file, so views into the text stay valid until close(). Anything else (a pipe,
/// an empty file, a file mmap refuses) is read whole as read_text_file does, with the same errors.
class FileText {
 public:
  /// Throws MapError naming the file, as read_text_file.
  explicit FileText(const std::filesystem::path& file);
  ~FileText();
  FileText(const FileText&) = delete;
  FileText& operator=(const FileText&) = delete;

  std::string_view text() const { return text_; }
  /// A hint: every byte before `p` (a pointer into text()) has been read for now. Whole pages
  /// before it leave the process's memory; a text read into memory keeps them. A pass through
  /// the text that starts again from its start is followed as well.
  void release_before(const char* p);
  /// Frees the text; text() is empty after.
  void close();

 private:
  std::string owned_;
  void* mapped_ = nullptr;
  std::size_t mapped_bytes_ = 0;
  std::size_t released_ = 0;  // bytes from the start given back in this pass (whole pages)
  std::string_view text_;
};

/// Called now and then by a reader that goes through a text from its start with a pointer into
/// the text: every byte before it has been read (FileText::release_before).
using ReadProgress = std::function<void(const char* read_up_to)>;

/// Throws MapError "<source>: line L, column C: <what>" if `text` holds a NUL byte, a control
/// character YAML does not allow, or bytes that are not UTF-8: the fast reader and yaml-cpp
/// would not agree on such text, and names holding it would make traces no JSON reader takes.
/// With `progress`, checks the text in pieces of whole lines and reports after each.
void check_text(std::string_view text, const std::string& source,
                const ReadProgress& progress = {});

}  // namespace mrpp::io::detail
