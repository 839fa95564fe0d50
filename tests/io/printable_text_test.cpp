#include "io/printable_text.h"

#include <gtest/gtest.h>

namespace motionopt {
namespace {

TEST(PrintableText, ControlBytesBecomeHexEscapes) {
  EXPECT_EQ(printable_text(std::string("a\0b\n\x7f", 5)), "a\\x00b\\x0a\\x7f");
}

TEST(PrintableText, PrintableAndUtf8TextIsKept) {
  EXPECT_EQ(printable_text("h\xc3\xa9llo world"), "h\xc3\xa9llo world");
  EXPECT_EQ(printable_text(""), "");
}

}  // namespace
}  // namespace motionopt
