// `mrpp --version` and `mrpp planners` read the library's one source of each fact: the generated
// version header and the planner registry.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "mrpp/core/version.hpp"
#include "mrpp/planners/registry.hpp"
#include "support/mrpp_cli.hpp"

using mrpp::test::run_mrpp;

TEST(CliCommands, VersionIsTheLibraryVersion) {
  const auto r = run_mrpp({"--version"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, std::string("mrpp ") + mrpp::kVersion + "\n");
  EXPECT_EQ(std::string(mrpp::kVersion), std::to_string(mrpp::kVersionMajor) + "." +
                                             std::to_string(mrpp::kVersionMinor) + "." +
                                             std::to_string(mrpp::kVersionPatch));
}

TEST(CliCommands, PlannersListsTheRegistryInOrder) {
  const auto r = run_mrpp({"planners"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  std::size_t next = 0;
  const auto& registry = mrpp::planners::planner_registry();
  while (std::getline(lines, line)) {
    if (line.rfind("    ", 0) == 0) continue;  // a parameter of the planner above
    ASSERT_LT(next, registry.size()) << line;
    EXPECT_EQ(line.substr(0, line.find(' ')), registry[next].name);
    EXPECT_NE(line.find(registry[next].description), std::string::npos) << line;
    ++next;
  }
  EXPECT_EQ(next, registry.size());
}
