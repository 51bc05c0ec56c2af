// JsonCursor: every failed read names the source and the JSON pointer, in
// the words asserted here; optional members keep their default when absent.
#include "core/base/json_reader.h"

#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace kinevo::core {
namespace {

using nlohmann::json;

TEST(ParseJson, ANumberTooLargeForADoubleIsAnErrorNotACrash) {
  Expected<json> bad = ParseJson("[0.5e99999]", "doc.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.message().rfind("doc.json: not valid JSON: ", 0), 0u) << bad.message();
  EXPECT_NE(bad.message().find("number overflow"), std::string::npos) << bad.message();
}

TEST(ParseJson, BadTextNamesTheSourceAndTheByte) {
  Expected<json> bad = ParseJson("{\"a\": }", "cfg.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.message().rfind("cfg.json: not valid JSON (byte 7): ", 0), 0u) << bad.message();
  Expected<json> good = ParseJson("{\"a\": 1}", "cfg.json");
  ASSERT_TRUE(good.ok()) << good.message();
  EXPECT_EQ((*good)["a"], 1);
}

TEST(JsonCursor, WrongTypesNameThePathAndBothTypes) {
  const json doc = json::parse(R"({"a": [1, "x", 2.5, null, true], "o": {}})");
  const JsonCursor root(doc, "cfg.json");
  const JsonCursor a = *root.Member("a");
  EXPECT_EQ(a.ExpectObject().message(), "cfg.json /a: expected an object, got an array");
  EXPECT_EQ(root.ExpectArray().message(), "cfg.json /: expected an array, got an object");
  EXPECT_EQ(a.Element(1).Number().message(), "cfg.json /a/1: expected a number, got a string");
  EXPECT_EQ(a.Element(2).Integer(0, 9).message(),
            "cfg.json /a/2: expected an integer, got a fractional number");
  EXPECT_EQ(a.Element(3).String().message(), "cfg.json /a/3: expected a string, got null");
  EXPECT_EQ(a.Element(0).Bool().message(), "cfg.json /a/0: expected a boolean, got a number");
  EXPECT_EQ(a.Element(4).Number().message(), "cfg.json /a/4: expected a number, got a boolean");
  EXPECT_EQ(root.Member("o")->Member("k").status().message(), "cfg.json /o: missing member \"k\"");
  EXPECT_EQ(a.Member("k").status().message(), "cfg.json /a: expected an object, got an array");
}

TEST(JsonCursor, IntegersOutsideTheirRangeSayTheRangeAndTheValue) {
  const json doc = json::parse(R"({"a": [0, 1, {"b": 12}], "big": 18446744073709551615})");
  const JsonCursor root(doc, "cfg.json");
  EXPECT_EQ(root.Member("a")->Element(2).IntegerAt("b", 1, 10).message(),
            "cfg.json /a/2/b: expected an integer in [1, 10], got 12");
  EXPECT_EQ(root.IntegerAt("big", 0, 100).message(),
            "cfg.json /big: expected an integer in [0, 100], got 18446744073709551615");
  Expected<int64_t> ok = root.Member("a")->Element(1).Integer(1, 1);
  ASSERT_TRUE(ok.ok()) << ok.message();
  EXPECT_EQ(*ok, 1);
}

TEST(JsonCursor, PathsEscapeSlashAndTilde) {
  const json doc = json::parse(R"({"a/b": {"c~d": "x"}})");
  const JsonCursor root(doc, "cfg.json");
  EXPECT_EQ(root.Member("a/b")->NumberAt("c~d").message(),
            "cfg.json /a~1b/c~0d: expected a number, got a string");
  EXPECT_EQ(JsonPointerToken("~/x"), "~0~1x");
}

TEST(JsonCursor, OptionalMembersRejectBadValues) {
  const json doc = json::parse(R"({"n": 1.5, "s": 3, "b": "yes", "i": 12, "f": 2.5, "list": []})");
  const JsonCursor root(doc, "cfg.json");
  double d = 0.25;
  EXPECT_EQ(root.OptionalNumber("n", 0.0, 1.0, &d).message(),
            "cfg.json /n: expected a number in [0, 1], got 1.5");
  EXPECT_EQ(root.OptionalNumber("b", 0.0, 1.0, &d).message(),
            "cfg.json /b: expected a number, got a string");
  EXPECT_EQ(d, 0.25);  // a failed read leaves the default
  int i = 3;
  EXPECT_EQ(root.OptionalInteger("i", 1, 10, &i).message(),
            "cfg.json /i: expected an integer in [1, 10], got 12");
  EXPECT_EQ(root.OptionalInteger("f", 1, 10, &i).message(),
            "cfg.json /f: expected an integer, got a fractional number");
  EXPECT_EQ(i, 3);  // a failed read leaves the default
  std::string s = "default";
  EXPECT_EQ(root.OptionalString("s", &s).message(), "cfg.json /s: expected a string, got a number");
  bool b = false;
  EXPECT_EQ(root.OptionalBool("b", &b).message(), "cfg.json /b: expected a boolean, got a string");
  EXPECT_EQ(s, "default");
  EXPECT_FALSE(b);
  const JsonCursor list = *root.Member("list");
  EXPECT_EQ(list.OptionalBool("x", &b).message(),
            "cfg.json /list: expected an object, got an array");
}

TEST(JsonCursor, OptionalMembersKeepTheirDefaultWhenAbsentAndReadWhenPresent) {
  const json doc = json::parse(R"({"n": 0.5, "i": 7, "s": "walk", "b": true, "f": 2})");
  const JsonCursor root(doc, "cfg.json");
  double d = -1.0, absent_d = -1.0;
  float f = 0.0f;
  int i = 0, absent_i = 42;
  int64_t wide = 0;
  std::string s, absent_s = "kept";
  bool b = false, absent_b = true;
  ASSERT_TRUE(root.OptionalNumber("n", 0.0, 1.0, &d).ok());
  ASSERT_TRUE(root.OptionalNumber("f", 0.0, 3.0, &f).ok());
  ASSERT_TRUE(root.OptionalInteger("i", 1, 10, &i).ok());
  ASSERT_TRUE(root.OptionalInteger("i", int64_t{7}, int64_t{7}, &wide).ok());
  ASSERT_TRUE(root.OptionalString("s", &s).ok());
  ASSERT_TRUE(root.OptionalBool("b", &b).ok());
  ASSERT_TRUE(root.OptionalNumber("none", 0.0, 1.0, &absent_d).ok());
  ASSERT_TRUE(root.OptionalInteger("none", 1, 10, &absent_i).ok());
  ASSERT_TRUE(root.OptionalString("none", &absent_s).ok());
  ASSERT_TRUE(root.OptionalBool("none", &absent_b).ok());
  EXPECT_EQ(d, 0.5);
  EXPECT_EQ(f, 2.0f);
  EXPECT_EQ(i, 7);
  EXPECT_EQ(wide, 7);
  EXPECT_EQ(s, "walk");
  EXPECT_TRUE(b);
  EXPECT_EQ(absent_d, -1.0);
  EXPECT_EQ(absent_i, 42);
  EXPECT_EQ(absent_s, "kept");
  EXPECT_TRUE(absent_b);
}

TEST(JsonCursor, ExpectKeysNamesTheFirstUnknownMember) {
  const json doc = json::parse(R"({"sel": {"method": "t", "tournament_sise": 2}, "x": 1})");
  const JsonCursor root(doc, "cfg.json");
  EXPECT_EQ(root.Member("sel")->ExpectKeys({"method", "tournament_size"}).message(),
            "cfg.json /sel/tournament_sise: unknown key");
  EXPECT_EQ(root.Member("x")->ExpectKeys({}).message(),
            "cfg.json /x: expected an object, got a number");
  EXPECT_TRUE(root.ExpectKeys({"sel", "x"}).ok());
}

TEST(JsonCursor, FindIsNulloptForAbsentMembersAndNonObjects) {
  const json doc = json::parse(R"({"a": [1], "b~/": {"c": 2}})");
  const JsonCursor root(doc, "cfg.json");
  EXPECT_FALSE(root.Find("none").has_value());
  EXPECT_FALSE(root.Member("a")->Find("0").has_value());  // an array has no members
  const std::optional<JsonCursor> c = root.Find("b~/")->Find("c");
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->path(), "/b~0~1/c");
  EXPECT_EQ(c->source(), "cfg.json");
  EXPECT_EQ(c->value(), 2);
  EXPECT_EQ(c->String().message(), "cfg.json /b~0~1/c: expected a string, got a number");
}

TEST(JsonCursor, ErrorAtNamesTheMemberWhetherOrNotItIsThere) {
  const json doc = json::parse(R"({"o": {"k": 1}})");
  const JsonCursor o = *JsonCursor(doc, "cfg.json").Member("o");
  EXPECT_EQ(o.ErrorAt("k", "too big").message(), "cfg.json /o/k: too big");
  EXPECT_EQ(o.ErrorAt("a/b", "required").message(), "cfg.json /o/a~1b: required");
  EXPECT_EQ(JsonCursor(doc, "cfg.json").ErrorAt("x", "bad").message(), "cfg.json /x: bad");
}

TEST(JsonCursor, FirstUnknownMemberIsTheFirstKeyOutsideTheList) {
  const json doc = json::parse(R"({"known": 1, "zeta": 2, "alpha": [3]})");
  const JsonCursor root(doc, "cfg.json");
  EXPECT_FALSE(root.Member("alpha")->FirstUnknownMember({}).has_value());  // not an object
  EXPECT_FALSE(root.FirstUnknownMember({"known", "zeta", "alpha"}).has_value());
  // nlohmann keeps keys sorted, so "alpha" comes before "zeta".
  const std::optional<JsonCursor> unknown = root.FirstUnknownMember({"known"});
  ASSERT_TRUE(unknown.has_value());
  EXPECT_EQ(unknown->path(), "/alpha");
  EXPECT_EQ(unknown->Error("no").message(), "cfg.json /alpha: no");
}

TEST(JsonCursor, CopiesAndChildrenKeepTheSourceAfterTheRootIsGone) {
  const json doc = json::parse(R"({"list": [10, 20]})");
  std::optional<JsonCursor> second;
  {
    std::string name = "a-source-name-longer-than-the-small-string-buffer.json";
    const JsonCursor root(doc, name);
    name.assign(name.size(), 'x');  // the cursor holds its own copy
    second = root.Member("list")->Element(1);
  }
  const JsonCursor copy = *second;
  EXPECT_EQ(copy.path(), "/list/1");
  EXPECT_EQ(copy.value(), 20);
  EXPECT_EQ(copy.Bool().message(),
            "a-source-name-longer-than-the-small-string-buffer.json /list/1: expected a boolean, "
            "got a number");
}

TEST(JsonTypeName, NamesEveryTypeWithItsArticle) {
  EXPECT_EQ(JsonTypeName(json()), "null");
  EXPECT_EQ(JsonTypeName(json::object()), "an object");
  EXPECT_EQ(JsonTypeName(json::array()), "an array");
  EXPECT_EQ(JsonTypeName(json("s")), "a string");
  EXPECT_EQ(JsonTypeName(json(true)), "a boolean");
  EXPECT_EQ(JsonTypeName(json(1)), "a number");
  EXPECT_EQ(JsonTypeName(json(1u)), "a number");
  EXPECT_EQ(JsonTypeName(json(1.5)), "a number");
}

}  // namespace
}  // namespace kinevo::core
