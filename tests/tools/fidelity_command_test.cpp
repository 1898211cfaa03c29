// `rlnav fidelity [--json]` end to end: what it prints is the library's report.
#include <string>

#include <gtest/gtest.h>

#include "command.h"
#include "rlnav/eval/fidelity.h"
#include "scratch_dir.h"

namespace rlnav {
namespace {

TEST(FidelityCommandTest, PrintsTheLibrarysReportAsTextOrJson) {
  const FidelityReport report = RunFidelity();
  const auto dir = test::CaseDirectory("rlnav_fidelity_");
  const test::CommandResult json = test::RunRlnav(dir, "fidelity --json");
  ASSERT_EQ(json.code, 0) << json.err;
  EXPECT_EQ(json.out, FormatFidelityJson(report));
  const test::CommandResult text = test::RunRlnav(dir, "fidelity");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_EQ(text.out, FormatFidelityText(report));
  EXPECT_EQ(test::RunRlnav(dir, "fidelity --no-such-flag").code, 2);
}

}  // namespace
}  // namespace rlnav
