// A check shared by the options tests: each change makes a default options struct invalid,
// and its Validate() names the field that is wrong.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "mocap/status.h"

namespace mocap::testing {

template <class Options>
struct BadOption {
  std::function<void(Options*)> change;
  std::string field;  // a word the message must contain
};

template <class Options>
void ExpectEachRejectedByName(const std::vector<BadOption<Options>>& cases) {
  EXPECT_TRUE(Options{}.Validate().ok()) << Options{}.Validate().message();
  for (const BadOption<Options>& c : cases) {
    Options o;
    c.change(&o);
    const Status s = o.Validate();
    EXPECT_EQ(s.code(), ErrorCode::kInvalidArgument) << c.field;
    EXPECT_NE(s.message().find(c.field), std::string::npos)
        << "'" << s.message() << "' does not name " << c.field;
  }
}

}  // namespace mocap::testing
