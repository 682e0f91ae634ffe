#include "mrpp/io/files.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <climits>
#include <csignal>
#include <cstring>
#include <streambuf>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "mrpp/core/text.hpp"

extern char** environ;

namespace mrpp::files {

namespace {

std::string errno_text(int err) {
  return std::strerror(err);
}

// ---- paths removed on SIGINT/SIGTERM -------------------------------------------------------
// Fixed slots of fixed buffers: the handler may only read memory that nobody frees, and may only
// call async-signal-safe functions (unlink, rmdir, signal, raise).

constexpr int kSlots = 64;
struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 armed
  bool is_dir = false;
  char path[PATH_MAX] = {};
};
std::array<Slot, kSlots> g_slots;

int arm_removal(const fs::path& p, bool is_dir) {
  const std::string s = p.string();
  if (s.size() + 1 > PATH_MAX) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_slots[i].state.compare_exchange_strong(expected, 1)) {
      g_slots[i].is_dir = is_dir;
      std::memcpy(g_slots[i].path, s.c_str(), s.size() + 1);
      g_slots[i].state.store(2);
      return i;
    }
  }
  return -1;  // more than kSlots at once: cleaned up by the destructors only
}

void disarm_removal(int slot) {
  if (slot >= 0) g_slots[slot].state.store(0);
}

extern "C" void remove_temporaries_and_die(int sig) {
  remove_temporaries_in_progress();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// ---- a stream over a file descriptor ---------------------------------------------------------

class FdBuf : public std::streambuf {
 public:
  explicit FdBuf(int fd) : fd_(fd) { setp(buffer_.data(), buffer_.data() + buffer_.size()); }
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    const char* p = pbase();
    std::size_t left = static_cast<std::size_t>(pptr() - pbase());
    while (left > 0 && error_ == 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        break;
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return error_ == 0;
  }

  int fd_;
  int error_ = 0;
  std::array<char, 1 << 16> buffer_{};
};

mode_t new_file_mode() {
  // umask can only be read by setting it; done once, before any worker thread writes files.
  static const mode_t mask = [] {
    const mode_t m = ::umask(022);
    ::umask(m);
    return m;
  }();
  return 0666 & ~mask;
}

/// The identity of a file for same-file checks.
struct Identity {
  bool is_stdout = false;
  bool exists = false;
  bool shareable = false;  // a character device (/dev/null): may be named twice
  dev_t dev = 0;
  ino_t ino = 0;
  fs::path resolved;
};

Identity identify(const fs::path& p) {
  Identity id;
  struct stat st {};
  if (is_stdout(p)) {
    id.is_stdout = true;
    if (::fstat(STDOUT_FILENO, &st) == 0) {
      id.exists = true;
      id.dev = st.st_dev;
      id.ino = st.st_ino;
      id.shareable = S_ISCHR(st.st_mode);
    }
    return id;
  }
  fs::path r = resolve_links(p);
  std::error_code ec;
  r = fs::absolute(r, ec);
  const fs::path parent = fs::weakly_canonical(r.parent_path(), ec);
  id.resolved = (ec ? r.parent_path() : parent) / r.filename();
  if (::stat(id.resolved.c_str(), &st) == 0) {
    id.exists = true;
    id.dev = st.st_dev;
    id.ino = st.st_ino;
    id.shareable = S_ISCHR(st.st_mode);
  }
  return id;
}

bool same_file(const Identity& a, const Identity& b) {
  if (a.is_stdout && b.is_stdout) return true;
  if (a.exists != b.exists) return false;
  if (a.exists) return a.dev == b.dev && a.ino == b.ino && !a.shareable;
  return a.resolved == b.resolved;
}

std::string describe(const NamedPath& n) {
  if (is_stdout(n.path)) return n.option + " - (standard output)";
  return n.option + " " + text::quoted(n.path.string(), 200);
}

std::uint64_t fnv1a64(std::string_view data) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : data) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace

FileError::FileError(const fs::path& path, const std::string& reason)
    : Error(path.string() + ": " + reason), reason_(reason) {}

// ---- reading ---------------------------------------------------------------------------------

std::string read_file(const fs::path& path, std::string_view what, std::size_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int err = errno;
    throw FileError(path, fmt::format("cannot open {}: {}", what,
                                      err == ENOENT ? "no such file" : errno_text(err)));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw FileError(path, fmt::format("cannot read {}", what));
  if (S_ISDIR(st.st_mode))
    throw FileError(path, fmt::format("cannot read {}: it is a directory", what));
  std::string data;
  if (S_ISREG(st.st_mode)) {
    if (static_cast<std::uint64_t>(st.st_size) > max_bytes) {
      throw FileError(path,
                      fmt::format("cannot read {}: larger than {} MiB", what, max_bytes >> 20));
    }
    data.reserve(static_cast<std::size_t>(st.st_size));
  }
  std::array<char, 1 << 16> buf{};
  for (;;) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw FileError(path, fmt::format("cannot read {}: {}", what, errno_text(errno)));
    }
    if (n == 0) break;
    if (data.size() + static_cast<std::size_t>(n) > max_bytes) {
      throw FileError(path,
                      fmt::format("cannot read {}: larger than {} MiB", what, max_bytes >> 20));
    }
    data.append(buf.data(), static_cast<std::size_t>(n));
  }
  return data;
}

// ---- paths -----------------------------------------------------------------------------------

bool is_stdout(const fs::path& path) {
  return path == "-" || path == "/dev/stdout";
}

fs::path resolve_links(const fs::path& path) {
  fs::path p = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    std::error_code ec;
    const fs::path to = fs::read_symlink(p, ec);
    if (ec) throw FileError(path, "cannot follow the symbolic link: " + ec.message());
    p = to.is_absolute() ? to : p.parent_path() / to;
  }
  throw FileError(path, "too many levels of symbolic links");
}

void check_distinct(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs) {
  std::vector<std::pair<const NamedPath*, Identity>> ins, outs;
  for (const NamedPath& n : inputs) {
    if (!n.path.empty()) ins.emplace_back(&n, identify(n.path));
  }
  for (const NamedPath& n : outputs) {
    if (n.path.empty()) continue;
    const Identity id = identify(n.path);
    for (const auto& [in, in_id] : ins) {
      if (same_file(id, in_id)) {
        throw ConfigError(
            fmt::format("{} is the same file as the input {}: refusing to overwrite it",
                        describe(n), describe(*in)));
      }
    }
    for (const auto& [other, other_id] : outs) {
      if (same_file(id, other_id)) {
        throw ConfigError(fmt::format("{} is the same file as {}: give each output its own file",
                                      describe(n), describe(*other)));
      }
    }
    outs.emplace_back(&n, id);
  }
}

// ---- writing ---------------------------------------------------------------------------------

struct OutputFile::Impl {
  std::string what;
  fs::path final_path;  // where the temporary is renamed to
  fs::path temp;        // empty when writing through
  int fd = -1;
  bool owns_fd = true;
  int slot = -1;
  bool done = false;
  std::unique_ptr<FdBuf> buf;
  std::unique_ptr<std::ostream> os;

  void discard() {
    if (owns_fd && fd >= 0) ::close(fd);
    fd = -1;
    if (!temp.empty()) ::unlink(temp.c_str());
    disarm_removal(slot);
    slot = -1;
  }
};

OutputFile::OutputFile(const fs::path& target, std::string_view what)
    : target_(target), impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.what = std::string(what);
  auto fail = [&](const std::string& why) -> FileError {
    return FileError(target, fmt::format("cannot write {}: {}", what, why));
  };
  if (target.empty()) throw fail("no file name");
  if (is_stdout(target)) {
    m.fd = STDOUT_FILENO;
    m.owns_fd = false;
  } else {
    m.final_path = resolve_links(target);
    struct stat st {};
    mode_t mode = new_file_mode();
    if (::stat(m.final_path.c_str(), &st) == 0) {
      if (S_ISDIR(st.st_mode)) throw fail("it is a directory");
      if (!S_ISREG(st.st_mode)) {
        // A device, FIFO or socket: write through it, never replace it.
        m.fd = ::open(m.final_path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
        if (m.fd < 0) throw fail(errno_text(errno));
      } else {
        if (::access(m.final_path.c_str(), W_OK) != 0) throw fail(errno_text(errno));
        mode = st.st_mode & 07777;
      }
    } else if (errno != ENOENT) {
      throw fail(errno_text(errno));
    }
    if (m.fd < 0) {
      const fs::path dir = m.final_path.has_parent_path() ? m.final_path.parent_path() : ".";
      std::string name =
          (dir / ("." + m.final_path.filename().string() + ".XXXXXX.partial")).string();
      m.fd = ::mkostemps(name.data(), 8, O_CLOEXEC);
      if (m.fd < 0) throw fail(errno_text(errno));
      m.temp = name;
      m.slot = arm_removal(m.temp, false);
      if (::fchmod(m.fd, mode) != 0) {
        const int err = errno;
        m.discard();
        throw fail(errno_text(err));
      }
    }
  }
  m.buf = std::make_unique<FdBuf>(m.fd);
  m.os = std::make_unique<std::ostream>(m.buf.get());
}

OutputFile::~OutputFile() {
  if (impl_ && !impl_->done) impl_->discard();
}

std::ostream& OutputFile::stream() {
  return *impl_->os;
}

const fs::path& OutputFile::temporary() const {
  return impl_->temp;
}

void OutputFile::commit() {
  Impl& m = *impl_;
  if (m.done) return;
  auto fail = [&](int err) {
    m.discard();
    m.done = true;
    throw FileError(target_, fmt::format("cannot write {}: {}", m.what,
                                         err == ENOSPC ? "no space left on the device (disk full)"
                                                       : errno_text(err)));
  };
  m.os->flush();
  if (m.buf->error() != 0) fail(m.buf->error());
  if (m.os->bad()) fail(EIO);
  if (!m.temp.empty()) {
    if (::fsync(m.fd) != 0 && errno != EINVAL) fail(errno);
    const int fd = m.fd;
    m.fd = -1;
    if (::close(fd) != 0) fail(errno);
    if (::rename(m.temp.c_str(), m.final_path.c_str()) != 0) fail(errno);
    m.temp.clear();
  } else if (m.owns_fd) {
    const int fd = m.fd;
    m.fd = -1;
    if (::close(fd) != 0) fail(errno);
  }
  disarm_removal(m.slot);
  m.slot = -1;
  m.done = true;
}

void make_folders(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw FileError(dir, "cannot create the folder: " + ec.message());
}

void check_writable(const fs::path& target, std::string_view what) {
  auto fail = [&](const std::string& why) {
    throw FileError(target, fmt::format("cannot write {}: {}", what, why));
  };
  if (target.empty()) fail("no file name");
  if (is_stdout(target)) return;
  const fs::path p = resolve_links(target);
  struct stat st {};
  if (::stat(p.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) fail("it is a directory");
    if (::access(p.c_str(), W_OK) != 0) fail(errno_text(errno));
    if (!S_ISREG(st.st_mode)) return;  // written through
  } else if (errno != ENOENT) {
    fail(errno_text(errno));
  }
  // The temporary goes into the same folder.
  const fs::path dir = p.has_parent_path() ? p.parent_path() : ".";
  if (::access(dir.c_str(), W_OK | X_OK) != 0) fail(errno_text(errno));
}

void write_file(const fs::path& target, std::string_view data, std::string_view what) {
  OutputFile out(target, what);
  out.stream().write(data.data(), static_cast<std::streamsize>(data.size()));
  out.commit();
}

// ---- staging ---------------------------------------------------------------------------------

StagingDir::StagingDir(const fs::path& parent, std::string_view prefix) {
  std::string name = (parent / fmt::format(".{}-XXXXXX", prefix)).string();
  if (::mkdtemp(name.data()) == nullptr) {
    throw FileError(parent, "cannot create a staging folder here: " + errno_text(errno));
  }
  path_ = name;
  slots_.push_back(arm_removal(path_, true));
}

StagingDir::~StagingDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
  for (int slot : slots_) disarm_removal(slot);
}

fs::path StagingDir::file(std::string_view name) {
  fs::path p = path_ / name;
  slots_.push_back(arm_removal(p, false));
  return p;
}

namespace {

nlohmann::json manifest_entry(const std::string& name, const std::string& data) {
  return {
      {"name", name}, {"bytes", data.size()}, {"fnv1a64", fmt::format("{:016x}", fnv1a64(data))}};
}

/// Removes OUT/manifest.json, moves `names` in from `staging` and writes a manifest listing
/// `kept` and them: a run killed half way leaves no manifest.
void publish(const StagingDir& staging, const fs::path& out_dir,
             const std::vector<std::string>& names, nlohmann::json kept) {
  const fs::path manifest = out_dir / kManifestName;
  if (::unlink(manifest.c_str()) != 0 && errno != ENOENT) {
    throw FileError(manifest, "cannot remove the old manifest: " + errno_text(errno));
  }
  for (const std::string& name : names) {
    const std::string data = read_file(staging.path() / name, "staged output");
    write_file(out_dir / name, data, "output");
    kept.push_back(manifest_entry(name, data));
  }
  const nlohmann::json j = {
      {"format", "mrpp-outputs"}, {"version", 1}, {"complete", true}, {"files", kept}};
  write_file(manifest, j.dump(2) + "\n", "manifest");
}

}  // namespace

void commit_outputs(const StagingDir& staging, const fs::path& out_dir,
                    const std::vector<std::string>& names) {
  publish(staging, out_dir, names, nlohmann::json::array());
}

void add_outputs(const StagingDir& staging, const fs::path& out_dir,
                 const std::vector<std::string>& names) {
  const fs::path manifest = out_dir / kManifestName;
  nlohmann::json old;
  try {
    old = nlohmann::json::parse(read_file(manifest, "manifest"));
  } catch (const nlohmann::json::exception& e) {
    throw FileError(manifest, std::string("not valid JSON: ") + e.what());
  }
  if (!old.is_object() || old.value("format", "") != "mrpp-outputs" || !old.contains("files") ||
      !old["files"].is_array()) {
    throw FileError(manifest, "not an mrpp output manifest");
  }
  nlohmann::json kept = nlohmann::json::array();
  for (const auto& f : old["files"]) {
    const bool replaced =
        f.is_object() && f.contains("name") && f["name"].is_string() &&
        std::find(names.begin(), names.end(), f["name"].get<std::string>()) != names.end();
    if (!replaced) kept.push_back(f);
  }
  publish(staging, out_dir, names, std::move(kept));
}

bool outputs_complete(const fs::path& out_dir, std::string* why) {
  auto no = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  try {
    const auto j = nlohmann::json::parse(read_file(out_dir / kManifestName, "manifest"));
    if (!j.is_object() || j.value("format", "") != "mrpp-outputs" || !j.value("complete", false) ||
        !j.contains("files") || !j["files"].is_array()) {
      return no("manifest.json is not an mrpp output manifest");
    }
    for (const auto& f : j["files"]) {
      const std::string name = f.at("name").get<std::string>();
      const std::string data = read_file(out_dir / name, "output");
      if (data.size() != f.at("bytes").get<std::size_t>() ||
          fmt::format("{:016x}", fnv1a64(data)) != f.at("fnv1a64").get<std::string>()) {
        return no(name + " does not match the manifest");
      }
    }
  } catch (const std::exception& e) {
    return no(e.what());
  }
  return true;
}

// ---- this program and others -----------------------------------------------------------------

fs::path running_executable() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw FileError("/proc/self/exe", "cannot find the running program: " + ec.message());
  return exe;
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const ProcessOptions& options)
    : options_(options) {
  if (argv.empty()) throw FileError("", "no program to run");
  int out[2] = {-1, -1}, err[2] = {-1, -1};
  if (::pipe2(out, O_CLOEXEC) != 0) throw FileError(argv[0], "cannot run: " + errno_text(errno));
  if (!options.merge_stderr && ::pipe2(err, O_CLOEXEC) != 0) {
    ::close(out[0]);
    ::close(out[1]);
    throw FileError(argv[0], "cannot run: " + errno_text(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, options.merge_stderr ? out[1] : err[1], STDERR_FILENO);
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int rc = ::posix_spawnp(&pid_, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out[1]);
  if (err[1] >= 0) ::close(err[1]);
  out_fd_ = out[0];
  err_fd_ = err[0];
  if (rc != 0) {
    ::close(out_fd_);
    if (err_fd_ >= 0) ::close(err_fd_);
    out_fd_ = err_fd_ = -1;
    pid_ = -1;
    throw FileError(argv[0], "cannot run: " + errno_text(rc));
  }
}

ChildProcess::~ChildProcess() {
  if (out_fd_ >= 0) ::close(out_fd_);
  if (err_fd_ >= 0) ::close(err_fd_);
  if (pid_ > 0 && !reaped_) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
}

void ChildProcess::send_signal(int sig) const {
  if (pid_ > 0 && !reaped_) ::kill(pid_, sig);
}

ProcessResult ChildProcess::wait() {
  ProcessResult r;
  const auto start = std::chrono::steady_clock::now();
  std::array<char, 1 << 16> buf{};
  while (out_fd_ >= 0 || err_fd_ >= 0) {
    std::array<pollfd, 2> fds{};
    nfds_t n = 0;
    if (out_fd_ >= 0) fds[n++] = {out_fd_, POLLIN, 0};
    if (err_fd_ >= 0) fds[n++] = {err_fd_, POLLIN, 0};
    int wait_ms = -1;
    if (options_.timeout_s) {
      const double left =
          *options_.timeout_s -
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (left <= 0) {
        ::kill(pid_, SIGKILL);
        wait_ms = 100;
      } else {
        wait_ms = static_cast<int>(left * 1000) + 1;
      }
    }
    const int ready = ::poll(fds.data(), n, wait_ms);
    if (ready < 0 && errno != EINTR) break;
    for (nfds_t k = 0; k < n; ++k) {
      if (fds[k].revents == 0) continue;
      int& fd = fds[k].fd == out_fd_ ? out_fd_ : err_fd_;
      std::string& sink = &fd == &out_fd_ ? r.out : r.err;
      const ssize_t got = ::read(fd, buf.data(), buf.size());
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) {
        ::close(fd);
        fd = -1;
        continue;
      }
      const std::size_t room = options_.max_output - std::min(options_.max_output, sink.size());
      const std::size_t keep = std::min(room, static_cast<std::size_t>(got));
      sink.append(buf.data(), keep);
      r.truncated = r.truncated || keep < static_cast<std::size_t>(got);
    }
  }
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0) {
    if (errno != EINTR) break;
  }
  reaped_ = true;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  return r;
}

ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options) {
  ChildProcess child(argv, options);
  return child.wait();
}

void remove_temporaries_in_progress() {
  for (int pass = 0; pass < 2; ++pass) {  // files first, then the (now empty) folders
    for (Slot& s : g_slots) {
      if (s.state.load() == 2 && s.is_dir == (pass == 1)) {
        if (s.is_dir) {
          ::rmdir(s.path);
        } else {
          ::unlink(s.path);
        }
      }
    }
  }
}

void install_signal_cleanup() {
  struct sigaction sa {};
  sa.sa_handler = remove_temporaries_and_die;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
  (void)new_file_mode();  // read the umask now, while there is one thread
}

}  // namespace mrpp::files
