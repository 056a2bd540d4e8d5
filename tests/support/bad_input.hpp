#pragma once
// The bad-input harness: a case with some keys overridden must be refused by `rockblast check`
// with exit code 2 and a message that names the key (and, where it helps, the fix).
#include <gtest/gtest.h>

#include <ostream>
#include <string>
#include <vector>

#include "support/cli.hpp"

namespace rb::test {

struct BadCase {
  std::string name;
  std::string config;
  std::vector<std::string> sets;
  std::string expect;
};

inline void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

inline void expect_refused(const BadCase& bc) {
  std::string args = "check " + source_path(bc.config);
  for (const auto& s : bc.sets) args += " --set '" + s + "'";
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(bc.expect), std::string::npos) << "message was: " << r.output;
}

}  // namespace rb::test
