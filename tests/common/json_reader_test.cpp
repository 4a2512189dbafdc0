#include "common/json_reader.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "common/limits.h"
#include "support/error_of.h"

using namespace plateau;

using plateau::test::error_of;

TEST(JsonReader, SyntaxErrorsGiveLineAndColumn) {
    const std::string text = "{\n  \"camera\": {\n    \"fov_deg\": 40,,\n  }\n}\n";
    const std::string e = error_of([&] { parse_json_text(text, "scene.json"); });
    // Line 3 is `    "fov_deg": 40,,`: the second comma, column 19, is the error.
    EXPECT_NE(e.find("scene.json:3:19: "), std::string::npos) << e;
    EXPECT_NE(e.find("invalid JSON"), std::string::npos) << e;
}

TEST(JsonReader, UnknownKeysSuggestTheNearestValidKey) {
    const auto doc = parse_json_text(R"({"camera": {"fvo_deg": 40}})", "s.json");
    JsonObject root(doc, "", "s.json");
    JsonObject cam = root.get_object("camera");
    cam.get_number("fov_deg", 40, 0, 180, true, true);
    cam.get_int("width", 640, 1, 16384);
    const std::string e = error_of([&] { cam.finish(); });
    EXPECT_EQ(e, "s.json: camera.fvo_deg: unknown key (did you mean 'fov_deg'?)");
}

TEST(JsonReader, WrongTypesAndRangesNameTheKeyAndValue) {
    const auto doc = parse_json_text(R"({"w": "wide", "fov": 180, "n": 2.5, "v": [1, 2], "b": 1})", "s.json");
    JsonObject o(doc, "camera", "s.json");
    EXPECT_EQ(error_of([&] { o.get_int("w", 1, 1, 10); }),
              "s.json: camera.w: expected an integer, got string \"wide\"");
    EXPECT_EQ(error_of([&] { o.get_number("fov", 40, 0, 180, true, true); }),
              "s.json: camera.fov: 180 is out of range (0, 180)");
    EXPECT_EQ(error_of([&] { o.get_int("n", 1, 1, 10); }), "s.json: camera.n: expected an integer, got number 2.5");
    EXPECT_EQ(error_of([&] { o.get_numbers("v", {}, 3); }),
              "s.json: camera.v: expected an array of 3 numbers, got [1,2]");
    EXPECT_EQ(error_of([&] { o.get_bool("b", false); }), "s.json: camera.b: expected true or false, got number 1");
}

TEST(JsonReader, OverridesSetNestedValuesWithJsonOrStrings) {
    nlohmann::json doc = {{"render", {{"scheme", "full"}}}};
    apply_json_override(doc, "render.scheme=rgb2");
    apply_json_override(doc, "camera.width=640");
    apply_json_override(doc, "camera.position=[1,2,3]");
    apply_json_override(doc, "output.spectral=true");
    EXPECT_EQ(doc["render"]["scheme"], "rgb2");
    EXPECT_EQ(doc["camera"]["width"], 640);
    EXPECT_EQ(doc["camera"]["position"][2], 3);
    EXPECT_EQ(doc["output"]["spectral"], true);
    EXPECT_THROW(apply_json_override(doc, "noequals"), Error);
    EXPECT_THROW(apply_json_override(doc, "render..x=1"), Error);
    EXPECT_THROW(apply_json_override(doc, "render.scheme.x=1"), Error);
}

TEST(JsonReader, EditDistance) {
    EXPECT_EQ(edit_distance("fov_deg", "fvo_deg"), 2u);
    EXPECT_EQ(edit_distance("", "abc"), 3u);
    EXPECT_EQ(edit_distance("width", "width"), 0u);
}

// Limits (common/limits.h): a document nested deeper than kMaxJsonDepth is refused while it is
// parsed, before any recursive walk of it (dump, destruction) could exhaust the stack.
TEST(JsonReader, DeepNestingIsRefusedWithTheFileName) {
    const int d = 60000;
    const std::string text = "{\"zzz\":" + std::string(d, '[') + std::string(d, ']') + "}";
    const std::string e = error_of([&] { parse_json_text(text, "n.json"); });
    EXPECT_EQ(e, "n.json: invalid JSON: nested deeper than 64 levels");
    // At the limit itself the document is fine.
    const std::string ok = std::string(limits::kMaxJsonDepth, '[') + std::string(limits::kMaxJsonDepth, ']');
    EXPECT_EQ(json_depth(parse_json_text(ok, "ok.json")), limits::kMaxJsonDepth);
}

TEST(JsonReader, NumbersBeyondADoubleAreAnErrorWithLineAndColumn) {
    const std::string e = error_of([] { parse_json_text("{\"camera\":\n {\"fov_deg\": 1e999}}", "o.json"); });
    EXPECT_EQ(e, "o.json:2:14: invalid JSON: number overflow parsing '1e999' (numbers must fit a double)");
}

TEST(JsonReader, OversizedDocumentsAreRefused) {
    const std::string text(limits::kMaxJsonBytes + 1, ' ');
    EXPECT_NE(error_of([&] { parse_json_text(text, "big.json"); }).find("big.json: the document has"),
              std::string::npos);
}

TEST(JsonReader, DepthIsMeasuredWithoutRecursion) {
    EXPECT_EQ(json_depth(nlohmann::json(1)), 0);
    EXPECT_EQ(json_depth(nlohmann::json::parse("[]")), 1);
    EXPECT_EQ(json_depth(nlohmann::json::parse(R"({"a": [1, {"b": [2]}]})")), 4);
}

TEST(JsonReader, OverridesAreBoundedInDepthToo) {
    nlohmann::json doc = nlohmann::json::object();
    const int d = 50000;
    const std::string deep = "camera.position=" + std::string(d, '[') + std::string(d, ']');
    EXPECT_EQ(error_of([&] { apply_json_override(doc, deep); }).substr(0, 25), "--set: 'camera.position=[");
    EXPECT_NE(error_of([&] { apply_json_override(doc, deep); }).find("nested deeper than 64 levels"),
              std::string::npos);
    std::string path;
    for (int i = 0; i < 100; ++i) path += "a.";
    EXPECT_NE(error_of([&] { apply_json_override(doc, path + "b=1"); }).find("nested deeper"), std::string::npos);
    EXPECT_NE(error_of([&] { apply_json_override(doc, "camera.fov_deg=1e999"); }).find("number overflow"),
              std::string::npos);
    // A value that is not JSON is a string, as before.
    apply_json_override(doc, "render.scheme=rgb2");
    EXPECT_EQ(doc["render"]["scheme"], "rgb2");
}

TEST(Error, OneLineEscapesControlCharacters) {
    EXPECT_EQ(one_line("camera.fo\nv: unknown key"), "camera.fo\\nv: unknown key");
    EXPECT_EQ(one_line("a\tb\rc\x01"), "a\\tb\\rc\\x01");
    EXPECT_EQ(one_line("caf\xc3\xa9"), "caf\xc3\xa9");  // UTF-8 stays as it is
}
