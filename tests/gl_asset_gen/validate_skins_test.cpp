// The validator's skin, animation and unused-object checks (validate_skins.cpp,
// validate_skin_data.cpp, validate_animations.cpp, validate_unused.cpp) on small documents written
// here: each code with its pointer and severity as glTF-Validator reports it, and the compiler
// refusing what the validator finds an Error in.
#include <catch2/catch.hpp>

#include "test_gltf.h"
#include "verve/gl_asset_gen/output/validation_report.h"
#include "verve/gl_asset_gen/validate/validate.h"

using namespace verve::gl_asset_gen;
using verve::diag::Severity;

namespace {

ValidationReport check_skins(const nlohmann::json& j) {
    const std::string text = j.dump();
    return validate_bytes(std::vector<std::uint8_t>(text.begin(), text.end()), "test.gltf", ".", {});
}

// The severity of the first issue with `code` at `pointer` ("" = any pointer), nullopt if none.
std::optional<Severity> issue(const ValidationReport& r, const std::string& code, const std::string& pointer = "") {
    for (const auto& i : r.issues) {
        if (i.diagnostic.code == code && (pointer.empty() || i.diagnostic.pointer == pointer))
            return i.diagnostic.severity;
    }
    return std::nullopt;
}

const verve::diag::Diagnostic* find(const ValidationReport& r, const std::string& code) {
    for (const auto& i : r.issues) {
        if (i.diagnostic.code == code) return &i.diagnostic;
    }
    return nullptr;
}

bool compiles(const nlohmann::json& j, bool strict = false) {
    verve::diag::Reporter r;
    Options options;
    options.strict = strict;
    const std::string text = j.dump();
    auto doc = load_from_memory(std::vector<std::uint8_t>(text.begin(), text.end()), "test.gltf", ".", options, r);
    if (doc) validate(*doc, r, strict);
    return doc && !r.has_errors();
}

std::vector<float> identity4() {
    return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
}

// The quad (test_gltf.h) skinned to two joints: node 0 draws mesh 0 with skin 0, node 1 is the
// root joint and node 2 its child joint; both joints' inverse bind matrices (accessor 6) are the
// identity by default. `joints` and `weights` are the 4 vertices' JOINTS_0 (accessor 4) and
// WEIGHTS_0 (accessor 5).
const std::vector<std::uint8_t> kJoints{0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0};
const std::vector<float> kWeights{0.5f, 0.5f, 0, 0, 0.25f, 0.75f, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};

nlohmann::json skinned(const std::vector<std::uint8_t>& joints = kJoints, const std::vector<float>& weights = kWeights,
                       const std::vector<float>& ibm = {}) {
    auto j = test::quad_document();
    std::vector<float> matrices = ibm;
    if (matrices.empty()) {
        for (int k = 0; k < 2; ++k) {
            for (float x : identity4()) matrices.push_back(x);
        }
    }
    test::Bin bin;
    const auto oj = bin.append(joints), ow = bin.append(weights), om = bin.append(matrices);
    j["buffers"].push_back({{"byteLength", bin.bytes.size()}, {"uri", bin.uri()}});
    const std::size_t v = j["bufferViews"].size();
    using Range = std::pair<std::size_t, std::size_t>;  // byte offset, length
    for (const Range& r : {Range{oj, joints.size()}, Range{ow, weights.size() * 4}, Range{om, matrices.size() * 4}})
        j["bufferViews"].push_back({{"buffer", 1}, {"byteOffset", r.first}, {"byteLength", r.second}});
    j["accessors"].push_back({{"bufferView", v}, {"componentType", 5121}, {"count", 4}, {"type", "VEC4"}});
    j["accessors"].push_back({{"bufferView", v + 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC4"}});
    j["accessors"].push_back(
        {{"bufferView", v + 2}, {"componentType", 5126}, {"count", matrices.size() / 16}, {"type", "MAT4"}});
    auto& attrs = j["meshes"][0]["primitives"][0]["attributes"];
    attrs["JOINTS_0"] = 4;
    attrs["WEIGHTS_0"] = 5;
    j["skins"] = {{{"joints", {1, 2}}, {"inverseBindMatrices", 6}, {"skeleton", 1}}};
    j["nodes"][0]["skin"] = 0;
    j["nodes"].push_back({{"children", {2}}});
    j["nodes"].push_back(nlohmann::json::object());
    j["scenes"][0]["nodes"] = {0, 1};
    return j;
}

// A node animated by one sampler: 2 key frames (input accessor 1, output accessor 2 of `type`).
nlohmann::json animated(const std::string& path, const std::string& type, std::size_t outputs,
                        const std::string& interpolation = "LINEAR") {
    auto j = test::quad_document();
    const std::size_t comps = type == "SCALAR" ? 1 : type == "VEC3" ? 3 : 4;
    test::Bin bin;
    const std::vector<float> times{0, 1};
    std::vector<float> values(outputs * comps, 0.0f);
    for (std::size_t e = 0; type == "VEC4" && e < outputs; ++e) values[e * 4 + 3] = 1;  // unit quaternions
    const auto ot = bin.append(times), ov = bin.append(values);
    j["buffers"].push_back({{"byteLength", bin.bytes.size()}, {"uri", bin.uri()}});
    const std::size_t view = j["bufferViews"].size(), acc = j["accessors"].size();
    j["bufferViews"].push_back({{"buffer", 1}, {"byteOffset", ot}, {"byteLength", 8}});
    j["bufferViews"].push_back({{"buffer", 1}, {"byteOffset", ov}, {"byteLength", values.size() * 4}});
    j["accessors"].push_back(
        {{"bufferView", view}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}, {"min", {0}}, {"max", {1}}});
    j["accessors"].push_back({{"bufferView", view + 1}, {"componentType", 5126}, {"count", outputs}, {"type", type}});
    j["animations"] = {{{"samplers", {{{"input", acc}, {"output", acc + 1}, {"interpolation", interpolation}}}},
                        {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", path}}}}}}}};
    return j;
}

}  // namespace

TEST_CASE("a valid skinned document has no error and compiles", "[validate][skin]") {
    const auto r = check_skins(skinned());
    for (const auto& i : r.issues)
        INFO(i.diagnostic.code << " " << i.diagnostic.pointer << " " << i.diagnostic.message);
    CHECK(r.errors == 0);
    CHECK(r.warnings == 0);
    CHECK(compiles(skinned()));
}

TEST_CASE("skins: inverse bind matrices' format and count", "[validate][skin]") {
    auto j = skinned();
    j["accessors"][6]["type"] = "MAT3";
    auto r = check_skins(j);
    CHECK(issue(r, "SKIN_IBM_INVALID_FORMAT", "/skins/0/inverseBindMatrices") == Severity::Error);
    CHECK(find(r, "SKIN_IBM_INVALID_FORMAT")->message ==
          "Invalid IBM accessor format '{MAT3, FLOAT}'. Must be one of ('{MAT4, FLOAT}').");

    j = skinned(kJoints, kWeights, identity4());  // one matrix for two joints
    r = check_skins(j);
    CHECK(issue(r, "INVALID_IBM_ACCESSOR_COUNT", "/skins/0/inverseBindMatrices") == Severity::Error);
    CHECK(find(r, "INVALID_IBM_ACCESSOR_COUNT")->message == "IBM accessor must have at least 2 elements. Found 1.");
    CHECK_FALSE(compiles(j));
}

TEST_CASE("skins: an inverse bind matrix whose last row is not (0, 0, 0, 1)", "[validate][skin]") {
    auto m = identity4();
    m[7] = 2;  // component 7: row 3 of column 1
    for (float x : identity4()) m.push_back(x);
    const auto j = skinned(kJoints, kWeights, m);
    const auto r = check_skins(j);
    CHECK(issue(r, "ACCESSOR_INVALID_IBM", "/skins/0/inverseBindMatrices") == Severity::Error);
    CHECK(find(r, "ACCESSOR_INVALID_IBM")->message ==
          "Matrix element at index 7 (component index 7) contains invalid value: 2.0.");
    CHECK(r.errors == 1);
    CHECK_FALSE(compiles(j));  // the compiler's data pass (validate_model_data) reads the same matrices
}

TEST_CASE("skins: joints without a common root, a skeleton that is not one", "[validate][skin]") {
    auto j = skinned();
    j["nodes"][1].erase("children");  // nodes 1 and 2 are two separate roots
    j["scenes"][0]["nodes"] = {0, 1, 2};
    auto r = check_skins(j);
    CHECK(issue(r, "SKIN_NO_COMMON_ROOT", "/skins/0/joints") == Severity::Error);
    CHECK(issue(r, "SKIN_SKELETON_INVALID", "/skins/0/skeleton") == Severity::Error);

    j = skinned();
    j["skins"][0]["skeleton"] = 2;  // the child joint is not an ancestor of joint 1
    r = check_skins(j);
    CHECK_FALSE(issue(r, "SKIN_NO_COMMON_ROOT"));
    CHECK(issue(r, "SKIN_SKELETON_INVALID", "/skins/0/skeleton") == Severity::Error);
}

TEST_CASE("skins: what a node with a skinned mesh may set", "[validate][skin]") {
    auto j = skinned();
    j["nodes"][0]["translation"] = {1, 2, 3};
    auto r = check_skins(j);
    CHECK(issue(r, "NODE_SKINNED_MESH_LOCAL_TRANSFORMS", "/nodes/0") == Severity::Warning);
    CHECK(r.errors == 0);

    j = skinned();
    j["nodes"].push_back({{"children", {0}}, {"scale", {2, 2, 2}}});
    j["scenes"][0]["nodes"] = {3, 1};
    r = check_skins(j);
    CHECK(issue(r, "NODE_SKINNED_MESH_NON_ROOT", "/nodes/0") == Severity::Info);
    CHECK(issue(r, "NODE_SKINNED_MESH_PARENT_TRANSFORMS", "/nodes/0") == Severity::Warning);

    j = skinned();
    j["nodes"][0].erase("skin");
    r = check_skins(j);
    CHECK(issue(r, "NODE_SKINNED_MESH_WITHOUT_SKIN", "/nodes/0") == Severity::Warning);

    j = skinned();
    j["meshes"][0]["primitives"][0]["attributes"].erase("JOINTS_0");
    j["meshes"][0]["primitives"][0]["attributes"].erase("WEIGHTS_0");
    r = check_skins(j);
    CHECK(issue(r, "NODE_SKIN_WITH_NON_SKINNED_MESH", "/nodes/0") == Severity::Error);

    j = skinned();
    j["scenes"] = {{{"nodes", {0}}}, {{"nodes", {1}}}};  // the joints are in another scene
    r = check_skins(j);
    CHECK(issue(r, "NODE_SKIN_NO_SCENE", "/nodes/0") == Severity::Error);
    CHECK_FALSE(compiles(j));
}

TEST_CASE("skins: influences of each vertex over all JOINTS_n / WEIGHTS_n sets", "[validate][skin]") {
    // Vertex 0: joint 5 is beyond the skin's 2 joints; vertex 1: joint 1 twice; vertex 2: joint 1
    // with weight 0, and weights summing to 0.5.
    const std::vector<std::uint8_t> joints{0, 5, 0, 0, 1, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0};
    const std::vector<float> weights{0.5f, 0.5f, 0, 0, 0.5f, 0.5f, 0, 0, 0.5f, 0, 0, 0, 1, 0, 0, 0};
    const auto r = check_skins(skinned(joints, weights));
    const std::string jp = "/meshes/0/primitives/0/attributes/JOINTS_0",
                      wp = "/meshes/0/primitives/0/attributes/WEIGHTS_0";
    CHECK(issue(r, "ACCESSOR_JOINTS_INDEX_OOB", jp) == Severity::Error);
    CHECK(find(r, "ACCESSOR_JOINTS_INDEX_OOB")->message ==
          "Joints accessor element at index 1 (component index 1) has value 5 that is greater than the maximum joint "
          "index (1) "
          "set by skin 0.");
    CHECK(issue(r, "ACCESSOR_JOINTS_INDEX_DUPLICATE", jp) == Severity::Error);
    CHECK(find(r, "ACCESSOR_JOINTS_INDEX_DUPLICATE")->message ==
          "Joints accessor element at index 5 (component index 1) has value 1 that is already in use for the vertex.");
    CHECK(issue(r, "ACCESSOR_JOINTS_USED_ZERO_WEIGHT", jp) == Severity::Warning);
    CHECK(issue(r, "ACCESSOR_WEIGHTS_NON_NORMALIZED", wp) == Severity::Error);
    // Vertex 0 sums to 0.5 once joint 5 is out (as glTF-Validator counts), vertex 1 to 0.5 once the
    // duplicate is out, vertex 2 to 0.5.
    std::size_t sums = 0;
    for (const auto& i : r.issues) sums += i.diagnostic.code == "ACCESSOR_WEIGHTS_NON_NORMALIZED";
    CHECK(sums == 3);
    CHECK(find(r, "ACCESSOR_WEIGHTS_NON_NORMALIZED")->message ==
          "Weights accessor elements (at indices 0..3) have non-normalized sum: 0.5.");
    CHECK_FALSE(compiles(skinned(joints, weights)));
}

TEST_CASE("animations: sampler accessors against the interpolation and the target path", "[validate][animation]") {
    CHECK(check_skins(animated("translation", "VEC3", 2)).errors == 0);
    CHECK(check_skins(animated("rotation", "VEC4", 6, "CUBICSPLINE")).errors == 0);

    auto r = check_skins(animated("scale", "VEC4", 2));
    CHECK(issue(r, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT", "/animations/0/channels/0/sampler") ==
          Severity::Error);
    CHECK(find(r, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT")->message ==
          "Invalid animation sampler output accessor format '{VEC4, FLOAT}' for path 'scale'. Must be one of "
          "('{VEC3, FLOAT}').");

    r = check_skins(animated("translation", "VEC3", 3));
    CHECK(issue(r, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT", "/animations/0/channels/0/sampler") ==
          Severity::Error);
    CHECK(find(r, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT")->message ==
          "Animation sampler output accessor of count 2 expected. Found 3.");
    r = check_skins(animated("translation", "VEC3", 2, "CUBICSPLINE"));  // 3 per key frame
    CHECK(find(r, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT")->message ==
          "Animation sampler output accessor of count 6 expected. Found 2.");

    auto j = animated("translation", "VEC3", 2);
    j["accessors"][4]["componentType"] = 5125;
    r = check_skins(j);
    CHECK(issue(r, "ANIMATION_SAMPLER_INPUT_ACCESSOR_INVALID_FORMAT", "/animations/0/samplers/0/input") ==
          Severity::Error);

    j = animated("translation", "VEC3", 3, "CUBICSPLINE");
    j["accessors"][4]["count"] = 1;
    j["bufferViews"][4]["byteLength"] = 4;
    j["accessors"][4]["max"] = {0};
    r = check_skins(j);
    CHECK(issue(r, "ANIMATION_SAMPLER_INPUT_ACCESSOR_TOO_FEW_ELEMENTS", "/animations/0/samplers/0/input") ==
          Severity::Error);
    // Animations are not compiled: the compiler tolerates the Error; --strict refuses it.
    CHECK(compiles(j));
    CHECK_FALSE(compiles(j, true));
}

TEST_CASE("animations: channel targets", "[validate][animation]") {
    auto j = animated("rotation", "VEC4", 2);
    j["nodes"][0]["matrix"] = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1};
    auto r = check_skins(j);
    CHECK(issue(r, "ANIMATION_CHANNEL_TARGET_NODE_MATRIX", "/animations/0/channels/0/target") == Severity::Error);

    r = check_skins(animated("weights", "SCALAR", 2));  // the quad has no morph targets
    CHECK(issue(r, "ANIMATION_CHANNEL_TARGET_NODE_WEIGHTS_NO_MORPHS", "/animations/0/channels/0/target") ==
          Severity::Error);

    j = animated("translation", "VEC3", 2);
    j["animations"][0]["channels"].push_back(j["animations"][0]["channels"][0]);
    r = check_skins(j);
    CHECK(issue(r, "ANIMATION_DUPLICATE_TARGETS", "/animations/0/channels/0/target") == Severity::Error);
    CHECK(find(r, "ANIMATION_DUPLICATE_TARGETS")->message == "Animation channel has the same target as channel 1.");
    j["animations"][0]["channels"][1]["target"]["path"] = "scale";  // another property: fine
    CHECK_FALSE(issue(check_skins(j), "ANIMATION_DUPLICATE_TARGETS"));

    j = skinned();
    const auto a = animated("translation", "VEC3", 2);
    j["buffers"].push_back(a["buffers"][1]);
    j["bufferViews"].push_back({{"buffer", 2}, {"byteLength", 8}});
    j["bufferViews"].push_back({{"buffer", 2}, {"byteOffset", 8}, {"byteLength", 24}});
    j["accessors"].push_back(
        {{"bufferView", 7}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}, {"min", {0}}, {"max", {1}}});
    j["accessors"].push_back({{"bufferView", 8}, {"componentType", 5126}, {"count", 2}, {"type", "VEC3"}});
    j["animations"] = {{{"samplers", {{{"input", 7}, {"output", 8}}}},
                        {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}}}}}};
    r = check_skins(j);
    CHECK(issue(r, "ANIMATION_CHANNEL_TARGET_NODE_SKIN", "/animations/0/channels/0/target/path") == Severity::Warning);
    CHECK(r.errors == 0);
}

TEST_CASE("UNUSED_OBJECT: objects nothing refers to are infos", "[validate][unused]") {
    auto j = test::quad_document();
    j["materials"] = {nlohmann::json::object()};  // no primitive uses it
    j["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 1.0}, {"znear", 0.1}}}}};
    j["nodes"].push_back(nlohmann::json::object());  // in no scene, nobody's child
    auto r = check_skins(j);
    CHECK(r.errors == 0);
    CHECK(r.warnings == 0);
    CHECK(issue(r, "UNUSED_OBJECT", "/materials/0") == Severity::Info);
    CHECK(issue(r, "UNUSED_OBJECT", "/cameras/0") == Severity::Info);
    CHECK(issue(r, "UNUSED_OBJECT", "/nodes/1") == Severity::Info);
    // The quad's TEXCOORD_0: no material samples it.
    CHECK(issue(r, "UNUSED_OBJECT", "/meshes/0/primitives/0/attributes/TEXCOORD_0") == Severity::Info);
    CHECK_FALSE(issue(r, "UNUSED_OBJECT", "/nodes/0"));
    CHECK_FALSE(issue(r, "UNUSED_OBJECT", "/meshes/0"));
    CHECK_FALSE(issue(r, "UNUSED_OBJECT", "/accessors/0"));
    CHECK_FALSE(issue(r, "UNUSED_OBJECT", "/bufferViews/0"));
    CHECK_FALSE(issue(r, "UNUSED_OBJECT", "/buffers/0"));
    CHECK(compiles(j));

    j = animated("translation", "VEC3", 2);
    j["animations"][0]["samplers"].push_back(j["animations"][0]["samplers"][0]);
    r = check_skins(j);
    CHECK(issue(r, "UNUSED_OBJECT", "/animations/0/samplers/1") == Severity::Info);
    CHECK_FALSE(issue(r, "UNUSED_OBJECT", "/animations/0/samplers/0"));

    // Joints count as used; a skeleton alone does not (glTF-Validator's skin/valid.gltf).
    r = check_skins(skinned());
    CHECK_FALSE(issue(r, "UNUSED_OBJECT", "/nodes/2"));
    CHECK_FALSE(issue(r, "UNUSED_OBJECT", "/skins/0"));
}

namespace {

// A document with one image of `bytes` (a data URI) that nothing uses.
nlohmann::json with_image(const std::vector<std::uint8_t>& bytes, const std::string& mime) {
    auto j = test::quad_document();
    j["images"] = {{{"uri", "data:" + mime + ";base64," + test::base64(bytes)}}};
    return j;
}

// The start of a PNG: signature and IHDR (8-bit RGBA) of width x height; the checks read no further.
std::vector<std::uint8_t> png_header(std::uint32_t width, std::uint32_t height) {
    std::vector<std::uint8_t> b{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
    for (std::uint32_t v : {width, height}) {
        for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<std::uint8_t>(v >> s));
    }
    b.insert(b.end(), {8, 6, 0, 0, 0, 0, 0, 0, 0});  // depth, colour type, ..., CRC
    return b;
}

}  // namespace

TEST_CASE("images: non-power-of-two dimensions, a JPEG whose segments cannot be walked", "[validate][image]") {
    auto r = check_skins(with_image(png_header(5, 3), "image/png"));
    CHECK(issue(r, "IMAGE_NPOT_DIMENSIONS", "/images/0") == Severity::Info);
    CHECK(find(r, "IMAGE_NPOT_DIMENSIONS")->message == "Image has non-power-of-two dimensions: 5x3.");
    CHECK(r.errors == 0);
    CHECK_FALSE(issue(check_skins(with_image(png_header(4, 256), "image/png")), "IMAGE_NPOT_DIMENSIONS"));

    // SOI, APP0 (length 4), SOF0 of 3 rows x 6 columns.
    const std::vector<std::uint8_t> jpeg{0xFF, 0xD8, 0xFF, 0xE0, 0, 4, 0, 0, 0xFF, 0xC0, 0,
                                         11,   8,    0,    3,    0, 6, 1, 1, 0x11, 0};
    r = check_skins(with_image(jpeg, "image/jpeg"));
    CHECK(find(r, "IMAGE_NPOT_DIMENSIONS")->message == "Image has non-power-of-two dimensions: 6x3.");
    CHECK_FALSE(issue(r, "IMAGE_DATA_INVALID"));

    std::vector<std::uint8_t> broken{0xFF, 0xD8, 0xFF, 0x00};  // glTF-Validator's invalid_image_data.jpg
    broken.resize(16, 0);
    r = check_skins(with_image(broken, "image/jpeg"));
    CHECK(issue(r, "IMAGE_DATA_INVALID", "/images/0") == Severity::Error);
    CHECK(find(r, "IMAGE_DATA_INVALID")->message == "Image data is invalid. Invalid JPEG marker segment length.");
}

TEST_CASE("skins and animations: hostile graphs stay linear and never crash", "[validate][skin]") {
    // A chain of 20,000 nodes, every one a joint of one skin (common roots: walked once per joint).
    nlohmann::json j;
    j["asset"] = {{"version", "2.0"}};
    const std::size_t n = 20000;
    j["nodes"] = nlohmann::json::array();
    for (std::size_t i = 0; i < n; ++i)
        j["nodes"].push_back(i + 1 < n ? nlohmann::json{{"children", {i + 1}}} : nlohmann::json::object());
    nlohmann::json joints = nlohmann::json::array();
    for (std::size_t i = 0; i < n; ++i) joints.push_back(i);
    j["skins"] = {{{"joints", joints}, {"skeleton", 0}}};
    j["scenes"] = {{{"nodes", {0}}}};
    auto r = check_skins(j);
    CHECK_FALSE(issue(r, "SKIN_NO_COMMON_ROOT"));
    CHECK_FALSE(issue(r, "SKIN_SKELETON_INVALID"));

    // Parent links that loop, joints on the loop, a skinned node under it, many duplicate channels.
    j = skinned();
    j["nodes"][2]["children"] = {1};
    j["nodes"][1]["children"] = {2, 0};
    j["scenes"][0]["nodes"] = {1};
    nlohmann::json channels = nlohmann::json::array();
    for (int c = 0; c < 3000; ++c) channels.push_back({{"sampler", 0}, {"target", {{"node", 1}, {"path", "scale"}}}});
    j["animations"] = {{{"samplers", {{{"input", 6}, {"output", 6}}}}, {"channels", channels}}};
    r = check_skins(j);
    CHECK(issue(r, "NODE_LOOP"));
    std::size_t duplicates = 0;
    for (const auto& i : r.issues) duplicates += i.diagnostic.code == "ANIMATION_DUPLICATE_TARGETS" ? i.count : 0;
    CHECK(duplicates == 2999);  // each channel names the next one
}

TEST_CASE("skins: weights that do not sum to 1 are an Error to the validator, a warning to the compiler",
          "[validate][skin]") {
    // The baking divides each vertex's weights by their sum (skin.cpp), so it tolerates them.
    const std::vector<float> weights{0.25f, 0.25f, 0, 0, 0.5f, 0.75f, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    const auto j = skinned(kJoints, weights);
    const auto r = check_skins(j);
    CHECK(issue(r, "ACCESSOR_WEIGHTS_NON_NORMALIZED", "/meshes/0/primitives/0/attributes/WEIGHTS_0") ==
          Severity::Error);
    CHECK(r.errors == 2);  // vertices 0 and 1
    CHECK(compile_tolerates("ACCESSOR_WEIGHTS_NON_NORMALIZED"));
    CHECK(compiles(j));
}

TEST_CASE("nodes: empty nodes, a default matrix, a matrix that is not TRS", "[validate][node]") {
    auto j = test::quad_document();
    j["nodes"].push_back(nlohmann::json::object());
    j["nodes"].push_back({{"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}, {"children", {1}}});
    j["nodes"].push_back({{"matrix", {1, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}, {"children", {0}}});  // a shear
    j["nodes"].push_back({{"matrix", {0, 2, 0, 0, -2, 0, 0, 0, 0, 0, 2, 0, 5, 6, 7, 1}}, {"extras", {{"k", 1}}}});
    j["scenes"][0]["nodes"] = {2, 3, 4};
    const auto r = check_skins(j);
    CHECK(issue(r, "NODE_EMPTY", "/nodes/1") == Severity::Info);
    CHECK_FALSE(issue(r, "NODE_EMPTY", "/nodes/4"));  // extras count
    CHECK(issue(r, "NODE_MATRIX_DEFAULT", "/nodes/2/matrix") == Severity::Info);
    CHECK(issue(r, "NODE_MATRIX_NON_TRS", "/nodes/3/matrix") == Severity::Error);
    CHECK_FALSE(issue(r, "NODE_MATRIX_NON_TRS", "/nodes/4/matrix"));  // rotation by 90 degrees, scale 2, translation
    CHECK(r.errors == 1);
    // The compiler bakes any matrix (a shear included): NODE_MATRIX_NON_TRS is a warning to it.
    CHECK(compile_tolerates("NODE_MATRIX_NON_TRS"));
    CHECK(compiles(j));
}

TEST_CASE("skins: influences are read in blocks, the vertex index carries across them", "[validate][skin]") {
    const std::size_t n = 5000;  // more than one block of 4096 vertices
    std::vector<std::uint8_t> joints(n * 4, 0);
    std::vector<float> weights(n * 4, 0);
    for (std::size_t v = 0; v < n; ++v) weights[v * 4] = v == 4500 ? 0.5f : 1.0f;
    auto j = skinned(joints, weights);
    j["accessors"][4]["count"] = n;
    j["accessors"][5]["count"] = n;
    const auto r = check_skins(j);
    std::size_t sums = 0;
    for (const auto& i : r.issues) sums += i.diagnostic.code == "ACCESSOR_WEIGHTS_NON_NORMALIZED";
    CHECK(sums == 1);
    REQUIRE(find(r, "ACCESSOR_WEIGHTS_NON_NORMALIZED"));
    CHECK(find(r, "ACCESSOR_WEIGHTS_NON_NORMALIZED")->message ==
          "Weights accessor elements (at indices 18000..18003) have non-normalized sum: 0.5.");
}
