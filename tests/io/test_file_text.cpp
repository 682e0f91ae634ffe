// A mapped map file cut short by another program while it is read (src/io/text_file.cpp): one
// error line naming the file and exit status 2, not a crash by SIGBUS. The reader's own class is
// used, so the file can be cut between mapping and reading.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../../src/io/text_file.hpp"
#include "support/temp_files.hpp"

namespace mrpp::io::detail {
namespace {

TEST(FileTextDeathTest, AFileCutShortWhileItIsReadEndsWithOneErrorLineNamingIt) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const test::TempDir dir("io", "file_text");
  const std::filesystem::path file = dir.path() / "cut.tmap2";
  {
    std::ofstream out(file, std::ios::binary);
    out << std::string(std::size_t{3} << 16, 'a');
  }
  EXPECT_EXIT(
      {
        FileText text(file);
        std::filesystem::resize_file(file, 0);
        const volatile char last = text.text().back();
        static_cast<void>(last);
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(2), "cut\\.tmap2: map file cut short by another program");
}

}  // namespace
}  // namespace mrpp::io::detail
