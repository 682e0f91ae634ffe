// The files module: reading, writing safely (temporary and rename for regular files, through for
// devices, FIFOs and links), same-file checks, staging with a manifest, running programs.

#include "mrpp/io/files.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>

#include "support/temp_files.hpp"

namespace {

namespace fs = std::filesystem;
using mrpp::files::FileError;
using mrpp::test::read_text;
using mrpp::test::TempDir;

void put(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const mrpp::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no mrpp::Error thrown";
  return {};
}

int entries(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(Files, ReadFileNamesTheFileAndWhy) {
  TempDir dir("io", "read");
  put(dir.path() / "a.txt", std::string("x\0y", 3));
  EXPECT_EQ(mrpp::files::read_file(dir.path() / "a.txt", "thing"), std::string("x\0y", 3));
  EXPECT_EQ(error_of([&] { mrpp::files::read_file(dir.path() / "none", "map file"); }),
            (dir.path() / "none").string() + ": cannot open map file: no such file");
  EXPECT_EQ(error_of([&] { mrpp::files::read_file(dir.path(), "trace"); }),
            dir.path().string() + ": cannot read trace: it is a directory");
  put(dir.path() / "big", std::string(100, 'x'));
  EXPECT_NE(error_of([&] {
              mrpp::files::read_file(dir.path() / "big", "trace", 99);
            }).find("larger than"),
            std::string::npos);
}

TEST(Files, OutputReplacesARegularFileOnlyOnCommit) {
  TempDir dir("io", "regular");
  const fs::path target = dir.path() / "out.txt";
  put(target, "old");
  ::chmod(target.c_str(), 0640);
  {
    mrpp::files::OutputFile out(target, "output");
    out.stream() << "new";
    EXPECT_EQ(read_text(target), "old");  // nobody sees half a file
    EXPECT_EQ(entries(dir.path()), 2);    // the target and the temporary beside it
    out.commit();
  }
  EXPECT_EQ(read_text(target), "new");
  EXPECT_EQ(entries(dir.path()), 1);
  EXPECT_EQ(fs::status(target).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  {
    mrpp::files::OutputFile out(target, "output");
    out.stream() << "abandoned";
  }  // no commit: an error happened
  EXPECT_EQ(read_text(target), "new");
  EXPECT_EQ(entries(dir.path()), 1);
}

TEST(Files, OutputFollowsSymbolicLinksAndKeepsThem) {
  TempDir dir("io", "link");
  fs::create_directories(dir.path() / "real");
  put(dir.path() / "real" / "t.txt", "old");
  fs::create_symlink("real/t.txt", dir.path() / "link.txt");  // relative to the link's folder
  fs::create_symlink("link.txt", dir.path() / "link2.txt");   // a chain
  mrpp::files::write_file(dir.path() / "link2.txt", "through", "output");
  EXPECT_TRUE(fs::is_symlink(dir.path() / "link.txt"));
  EXPECT_TRUE(fs::is_symlink(dir.path() / "link2.txt"));
  EXPECT_EQ(read_text(dir.path() / "real" / "t.txt"), "through");
  // A dangling link: its target is created.
  fs::create_symlink("real/new.txt", dir.path() / "dangling.txt");
  mrpp::files::write_file(dir.path() / "dangling.txt", "made", "output");
  EXPECT_TRUE(fs::is_symlink(dir.path() / "dangling.txt"));
  EXPECT_EQ(read_text(dir.path() / "real" / "new.txt"), "made");
  // A loop is an error, not a hang.
  fs::create_symlink("loop2", dir.path() / "loop1");
  fs::create_symlink("loop1", dir.path() / "loop2");
  EXPECT_NE(error_of([&] {
              mrpp::files::write_file(dir.path() / "loop1", "x", "output");
            }).find("too many levels of symbolic links"),
            std::string::npos);
}

TEST(Files, OutputWritesThroughAFifo) {
  TempDir dir("io", "fifo");
  const fs::path fifo = dir.path() / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = mrpp::files::read_file(fifo, "fifo"); });
  mrpp::files::write_file(fifo, "down the pipe", "output");
  reader.join();
  EXPECT_EQ(got, "down the pipe");
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(entries(dir.path()), 1);
}

TEST(Files, OutputWritesThroughACharacterDevice) {
  TempDir dir("io", "device");
  const fs::path dev = dir.path() / "mynull";
  if (::mknod(dev.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) {
    GTEST_SKIP() << "mknod needs root (CI runs as root): " << std::strerror(errno);
  }
  mrpp::files::write_file(dev, "into the void", "output");
  struct stat st {};
  ASSERT_EQ(::stat(dev.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  EXPECT_EQ(st.st_rdev, makedev(1, 3));
  EXPECT_EQ(entries(dir.path()), 1);
}

TEST(Files, OutputRefusesADirectoryAndAMissingFolderUpFront) {
  TempDir dir("io", "refuse");
  EXPECT_EQ(error_of([&] { mrpp::files::OutputFile out(dir.path(), "trace"); }),
            dir.path().string() + ": cannot write trace: it is a directory");
  EXPECT_NE(error_of([&] {
              mrpp::files::OutputFile out(dir.path() / "no" / "x", "trace");
            }).find("cannot write trace: No such file or directory"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              mrpp::files::check_writable(dir.path(), "output");
            }).find("it is a directory"),
            std::string::npos);
  EXPECT_NO_THROW(mrpp::files::check_writable(dir.path() / "new.txt", "output"));
  EXPECT_EQ(entries(dir.path()), 0);
}

TEST(Files, SameFileChecks) {
  TempDir dir("io", "same");
  const fs::path map = dir.path() / "m.tmap2";
  put(map, "x");
  fs::create_hard_link(map, dir.path() / "hard.tmap2");
  fs::create_symlink("m.tmap2", dir.path() / "soft.tmap2");
  using mrpp::files::check_distinct;
  const auto refuse = [&](const std::vector<mrpp::files::NamedPath>& in,
                          const std::vector<mrpp::files::NamedPath>& out) {
    return error_of([&] { check_distinct(in, out); });
  };
  EXPECT_EQ(refuse({{"--map", map}}, {{"--trace", map}}),
            "--trace '" + map.string() + "' is the same file as the input --map '" + map.string() +
                "': refusing to overwrite it");
  EXPECT_NE(refuse({{"--map", map}}, {{"--trace", dir.path() / "hard.tmap2"}}), "");
  EXPECT_NE(refuse({{"--map", map}}, {{"--trace", dir.path() / "soft.tmap2"}}), "");
  EXPECT_NE(refuse({{"--map", map}}, {{"--trace", dir.path() / "." / "m.tmap2"}}), "");
  // Outputs that do not exist yet, named two ways.
  EXPECT_NE(refuse({}, {{"--trace", dir.path() / "x.json"},
                        {"--metrics-json", dir.path() / "sub" / ".." / "x.json"}})
                .find("is the same file as --trace"),
            std::string::npos);
  EXPECT_NE(refuse({}, {{"--trace", "-"}, {"--metrics-json", "/dev/stdout"}}), "");
  // Different files, empty options and a device named twice are all fine.
  EXPECT_NO_THROW(
      check_distinct({{"--map", map}, {"--fleet", ""}}, {{"--trace", dir.path() / "t.jsonl"},
                                                         {"--metrics-json", dir.path() / "m.json"},
                                                         {"--view", ""}}));
  EXPECT_NO_THROW(check_distinct({}, {{"--trace", "/dev/null"}, {"--metrics-json", "/dev/null"}}));
}

TEST(Files, StagingFolderIsPrivateAndGoesAway) {
  TempDir dir("io", "staging");
  fs::path where;
  {
    mrpp::files::StagingDir a(dir.path(), "mrpp-test");
    mrpp::files::StagingDir b(dir.path(), "mrpp-test");
    EXPECT_NE(a.path(), b.path());  // never reused, never predictable
    EXPECT_EQ(a.path().filename().string().rfind(".mrpp-test-", 0), 0u);
    EXPECT_EQ(fs::status(a.path()).permissions() & fs::perms::all, fs::perms::owner_all);
    put(a.file("x.csv"), "data");
    where = a.path();
  }
  EXPECT_FALSE(fs::exists(where));
  EXPECT_EQ(entries(dir.path()), 0);
  EXPECT_NE(error_of([&] {
              mrpp::files::StagingDir s(dir.path() / "missing", "x");
            }).find("cannot create a staging folder"),
            std::string::npos);
}

TEST(Files, CommittedOutputsCarryAManifest) {
  TempDir dir("io", "commit");
  const fs::path out = dir.path() / "out";
  fs::create_directories(out);
  put(out / "summary.md", "old summary");
  put(out / "notes.txt", "the user's own file");
  {
    mrpp::files::StagingDir staging(out, "mrpp-test");
    put(staging.file("trials.csv"), "a,b\n1,2\n");
    put(staging.file("summary.md"), "new summary");
    mrpp::files::commit_outputs(staging, out, {"trials.csv", "summary.md"});
  }
  EXPECT_EQ(read_text(out / "summary.md"), "new summary");
  EXPECT_EQ(read_text(out / "notes.txt"), "the user's own file");
  std::string why;
  EXPECT_TRUE(mrpp::files::outputs_complete(out, &why)) << why;
  EXPECT_EQ(entries(out), 4);  // trials.csv, summary.md, notes.txt, manifest.json
  // A set whose files changed after the commit (a later run killed half way) is not complete.
  put(out / "trials.csv", "a,b\n3,4\n");
  EXPECT_FALSE(mrpp::files::outputs_complete(out, &why));
  EXPECT_NE(why.find("trials.csv"), std::string::npos);
  fs::remove(out / mrpp::files::kManifestName);
  EXPECT_FALSE(mrpp::files::outputs_complete(out));
}

TEST(Files, AddedOutputsJoinTheCommittedSet) {
  TempDir dir("io", "add_outputs");
  const fs::path out = dir.path() / "out";
  fs::create_directories(out);
  mrpp::files::StagingDir staging(out, "mrpp-test");
  // Without a committed set there is nothing to add to.
  put(staging.file("noise.csv"), "n\n1\n");
  EXPECT_NE(
      error_of([&] { mrpp::files::add_outputs(staging, out, {"noise.csv"}); }).find("manifest"),
      std::string::npos);
  EXPECT_FALSE(fs::exists(out / "noise.csv"));
  put(staging.file("trials.csv"), "a,b\n1,2\n");
  mrpp::files::commit_outputs(staging, out, {"trials.csv"});
  mrpp::files::add_outputs(staging, out, {"noise.csv"});
  std::string why;
  EXPECT_TRUE(mrpp::files::outputs_complete(out, &why)) << why;
  const std::string manifest = read_text(out / mrpp::files::kManifestName);
  EXPECT_NE(manifest.find("\"trials.csv\""), std::string::npos) << manifest;
  EXPECT_NE(manifest.find("\"noise.csv\""), std::string::npos) << manifest;
  // The manifest checks the added file too; adding it again replaces its entry.
  put(out / "noise.csv", "changed\n");
  EXPECT_FALSE(mrpp::files::outputs_complete(out, &why));
  EXPECT_NE(why.find("noise.csv"), std::string::npos);
  mrpp::files::add_outputs(staging, out, {"noise.csv"});
  EXPECT_TRUE(mrpp::files::outputs_complete(out, &why)) << why;
  const std::string again = read_text(out / mrpp::files::kManifestName);
  EXPECT_EQ(again.find("\"noise.csv\""), again.rfind("\"noise.csv\"")) << again;
}

TEST(Files, RunProcessPassesArgumentsVerbatim) {
  // No shell: quotes, spaces, $ and ; in an argument reach the program as they are.
  const std::string tricky = "it's \"$HOME\"; echo pwned `x` \\ *";
  const auto r = mrpp::files::run_process({"printf", "%s|%s", tricky, "two"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, tricky + "|two");
  const auto e = mrpp::files::run_process({"sh", "-c", "echo out; echo err >&2; exit 7"});
  EXPECT_EQ(e.exit_code, 7);
  EXPECT_EQ(e.out, "out\n");
  EXPECT_EQ(e.err, "err\n");
  mrpp::files::ProcessOptions merged;
  merged.merge_stderr = true;
  EXPECT_EQ(mrpp::files::run_process({"sh", "-c", "echo a; echo b >&2"}, merged).out, "a\nb\n");
  EXPECT_THROW(mrpp::files::run_process({"/no/such/program"}), FileError);
}

TEST(Files, RunProcessTimesOutAndReportsSignals) {
  mrpp::files::ProcessOptions quick;
  quick.timeout_s = 0.2;
  const auto r = mrpp::files::run_process({"sleep", "30"}, quick);
  EXPECT_EQ(r.signal, SIGKILL);
  EXPECT_EQ(r.exit_code, -1);
  mrpp::files::ChildProcess child({"sleep", "30"});
  child.send_signal(SIGTERM);
  EXPECT_EQ(child.wait().signal, SIGTERM);
}

TEST(Files, RunningExecutableIsThisTest) {
  EXPECT_EQ(mrpp::files::running_executable().filename(), "test_io");
}

}  // namespace
