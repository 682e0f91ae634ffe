#pragma once
// The one way mrpp reads and writes users' files, finds itself and runs other programs.
//
// Rules it keeps for every command:
//  * an output is written to a private temporary file beside it and renamed into place only when
//    complete, so nobody ever sees half a file and a failed run leaves nothing behind;
//  * an output that exists and is not a regular file is written through, never replaced: a
//    device (/dev/null) or a FIFO is opened and written, a symbolic link is followed to its
//    target (which then gets the temporary-and-rename treatment), and "-" or /dev/stdout means
//    standard output;
//  * no output may be the same file as an input or as another output: check_distinct() refuses
//    that before any work is done;
//  * on SIGINT or SIGTERM the temporaries in progress are removed (install_signal_cleanup()).

#include <sys/types.h>

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "mrpp/core/error.hpp"

namespace mrpp::files {

namespace fs = std::filesystem;

/// A file that cannot be read or written. what() is "<path>: <reason>".
class FileError : public Error {
 public:
  FileError(const fs::path& path, const std::string& reason);
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

/// Larger inputs are refused rather than read: no map, fleet or trace mrpp makes comes close.
inline constexpr std::size_t kMaxInputBytes = std::size_t{1} << 30;

/// The whole file. `what` names it in errors: "<path>: cannot open map file: no such file",
/// "<path>: cannot read trace: it is a directory". Throws FileError.
std::string read_file(const fs::path& path, std::string_view what,
                      std::size_t max_bytes = kMaxInputBytes);

/// True for "-" and "/dev/stdout": standard output.
bool is_stdout(const fs::path& path);

/// Where writing to `path` lands: `path` itself, or the end of its chain of symbolic links
/// (relative links taken from the link's folder). Throws FileError for a loop of links.
fs::path resolve_links(const fs::path& path);

/// A file named on the command line, with the option that named it (for messages).
struct NamedPath {
  std::string option;  ///< "--map", "--trace", "TRACE", ...
  fs::path path;
};

/// Throws ConfigError "<option> <path>: is the same file as <option> <path>" when an output is
/// the same file as an input or as another output (by device and inode when it exists, else by
/// its resolved absolute path; "-" is standard output). Devices such as /dev/null may be named
/// more than once. Paths that are empty are skipped.
void check_distinct(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs);

/// An output file (see the rules above). Construct it before the work, so that an output that
/// cannot be written stops the run early; write to stream(); commit() when done. Without
/// commit() (an error, an exception) the temporary is removed and the target is untouched.
class OutputFile {
 public:
  /// `what` names the file in errors ("trace", "map file"). Throws FileError when the target
  /// is a directory, cannot be opened, or its folder cannot hold the temporary.
  OutputFile(const fs::path& target, std::string_view what);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::ostream& stream();
  /// Flushes, syncs and renames the temporary over the target (or, writing through, flushes).
  /// Throws FileError naming the target if any write failed (disk full, closed pipe).
  void commit();

  const fs::path& target() const { return target_; }
  /// The temporary being written, empty when writing through.
  const fs::path& temporary() const;

 private:
  struct Impl;
  fs::path target_;
  std::unique_ptr<Impl> impl_;
};

/// Creates `dir` and its missing parents; throws FileError naming it if that fails.
void make_folders(const fs::path& dir);

/// Throws FileError, as OutputFile would, if `target` could not be written: a directory, a file
/// or device without write permission, a folder that is missing or read-only. Creates nothing:
/// for commands that write their outputs only at the end of a long run.
void check_writable(const fs::path& target, std::string_view what);

/// OutputFile in one go: writes `data` to `target` and commits.
void write_file(const fs::path& target, std::string_view data, std::string_view what);

/// A private folder (mkdtemp, mode 0700) made inside `parent` for staging outputs, removed with
/// everything in it unless released. Its name starts with '.', so folder scans skip it.
class StagingDir {
 public:
  StagingDir(const fs::path& parent, std::string_view prefix);
  ~StagingDir();
  StagingDir(const StagingDir&) = delete;
  StagingDir& operator=(const StagingDir&) = delete;

  const fs::path& path() const { return path_; }
  /// path() / name, registered for removal on SIGINT/SIGTERM.
  fs::path file(std::string_view name);

 private:
  fs::path path_;
  std::vector<int> slots_;  // signal-cleanup registrations
};

/// The file that lists a committed output set (commit_outputs).
inline constexpr std::string_view kManifestName = "manifest.json";

/// Moves `names` from `staging` into `out_dir` as one set: the old OUT/manifest.json is removed
/// first, the files are renamed into place, and a new manifest naming each file with its size and
/// FNV-1a 64 checksum is written last. So a set with a manifest whose checksums match is complete
/// and consistent; a run killed half way leaves no manifest. Throws FileError.
void commit_outputs(const StagingDir& staging, const fs::path& out_dir,
                    const std::vector<std::string>& names);

/// Adds `names` from `staging` to the set commit_outputs committed in `out_dir`, in the same way:
/// the manifest is removed first, the files are moved in, and a manifest naming the old set and
/// these (a name already listed is replaced) is written last. Throws FileError, also when
/// OUT/manifest.json is missing or not a manifest.
void add_outputs(const StagingDir& staging, const fs::path& out_dir,
                 const std::vector<std::string>& names);

/// Whether OUT/manifest.json exists and every file it names has its size and checksum; `why`
/// gets the reason otherwise.
bool outputs_complete(const fs::path& out_dir, std::string* why = nullptr);

/// The running program (/proc/self/exe). Throws FileError if it cannot be found.
fs::path running_executable();

/// How a child process ended and what it printed.
struct ProcessResult {
  int exit_code = -1;      ///< exit status, or -1 if it was killed
  int signal = 0;          ///< the signal that killed it, or 0
  std::string out, err;    ///< standard output and standard error (err empty when merged)
  bool truncated = false;  ///< output past max_output was dropped
};

struct ProcessOptions {
  bool merge_stderr = false;           ///< stderr into `out`, in order
  std::size_t max_output = 16u << 20;  ///< bytes kept of each stream
  std::optional<double> timeout_s;     ///< SIGKILL after this long
};

/// Runs argv[0] (a path, or a name looked up in PATH) with argv, without a shell: no quoting,
/// nothing an argument holds is interpreted. Standard input is /dev/null. Throws FileError when
/// the program cannot be started.
ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options = {});

/// A running child (run_process in steps, for callers that signal it while it runs).
class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& argv, const ProcessOptions& options = {});
  ~ChildProcess();  ///< kills and reaps a child that is still running
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  void send_signal(int sig) const;
  /// Reads its output until it exits, then reaps it.
  ProcessResult wait();

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1, err_fd_ = -1;
  ProcessOptions options_;
  bool reaped_ = false;
};

/// Removes every temporary file and staging folder in progress; async-signal-safe, for handlers
/// that end the process.
void remove_temporaries_in_progress();

/// Installs SIGINT, SIGTERM and SIGHUP handlers that remove every temporary file and staging
/// folder in progress, then end the process by the same signal. Call once, early in main().
void install_signal_cleanup();

}  // namespace mrpp::files
