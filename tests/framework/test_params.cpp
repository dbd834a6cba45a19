#include <gtest/gtest.h>

#include "yolotag/errors.hpp"
#include "yolotag/params.hpp"

using namespace yolotag;

TEST(ParamSpec, ChecksRangesTypesAndChoices) {
  ParamSchema s;
  s.add_int("n", 2).range(1, 8);
  s.add_double("x", 0.5).at_least(0.0);
  s.add_enum("mode", {"a", "b"}, "a");
  s.add_double_list("v", {0, 0, 0}).size(3);
  EXPECT_EQ(s.find("n")->check(ParamValue(std::int64_t(3))), "");
  EXPECT_NE(s.find("n")->check(ParamValue(std::int64_t(9))).find("out of range: int in [1, 8]"), std::string::npos);
  EXPECT_NE(s.find("n")->check(ParamValue(2.5)).find("expected an int"), std::string::npos);
  EXPECT_EQ(s.find("x")->check(ParamValue(std::int64_t(3))), "");  // ints widen to doubles
  EXPECT_NE(s.find("x")->check(ParamValue(-1.0)).find(">= 0"), std::string::npos);
  EXPECT_NE(s.find("mode")->check(ParamValue(std::string("c"))).find("one of {a, b}"), std::string::npos);
  EXPECT_NE(s.find("v")->check(ParamValue(std::vector<double>{1, 2})).find("expected 3 elements"), std::string::npos);
}

TEST(ParamSchema, RefusesTwoDeclarationsOfOneName) {
  ParamSchema s;
  s.add_int("n", 1);
  EXPECT_THROW(s.add_double("n", 1.0), Error);
}

TEST(Params, TypedAccessWidensIntsAndNamesMissingParameters) {
  Params p({{"i", ParamValue(std::int64_t(4))}, {"s", ParamValue(std::string("text"))}});
  EXPECT_EQ(p.get_int("i"), 4);
  EXPECT_DOUBLE_EQ(p.get_double("i"), 4.0);
  EXPECT_EQ(p.get_string("s"), "text");
  try {
    p.get_double("absent");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'absent'"), std::string::npos);
  }
  EXPECT_THROW(p.get_bool("s"), Error);
}
