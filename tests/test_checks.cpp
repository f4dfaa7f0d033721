#include <gtest/gtest.h>

#include <limits>
#include <motif/core/check.hpp>
#include <string>

#include "message_of.hpp"

using motif::test::message_of;

TEST(Checks, MessagesNameTheArgumentAndValue) {
  const auto m = message_of([] { motif::detail::require_positive("f", "sigma0", -2.0); });
  EXPECT_NE(m.find("'sigma0'"), std::string::npos) << m;
  EXPECT_NE(m.find("-2"), std::string::npos) << m;
  EXPECT_NE(message_of([] { motif::detail::require_positive("f", "x", std::nan("")); }), "");
  EXPECT_EQ(message_of([] { motif::detail::require_positive("f", "x", 1.0); }), "");
  Eigen::Vector3d v(1.0, std::numeric_limits<double>::infinity(), 0.0);
  const auto mf = message_of([&] { motif::detail::require_finite("f", "start", v); });
  EXPECT_NE(mf.find("'start'"), std::string::npos) << mf;
  EXPECT_NE(mf.find("(1, 0)"), std::string::npos) << mf;
}
