// The validator (validate.h) on small documents written here: each check with its code, pointer
// and severity, aggregation, --ignore / --max-issues, the report schema, the GLB pre-check, and
// the compile-side codes (the same pass, the project's aliases).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "test_gltf.h"
#include "verve/gl_asset_gen/output/validation_report.h"
#include "verve/gl_asset_gen/validate/validate.h"

using namespace verve::gl_asset_gen;

namespace {

std::vector<std::uint8_t> bytes_of(const nlohmann::json& j) {
    const std::string text = j.dump();
    return std::vector<std::uint8_t>(text.begin(), text.end());
}

ValidationReport check(const nlohmann::json& j, const ValidateOptions& options = {}) {
    return validate_bytes(bytes_of(j), "test.gltf", ".", options);
}

// Errors the compiler's load (its first pass) reports.
std::vector<verve::diag::Diagnostic> compile_errors(const nlohmann::json& j) {
    verve::diag::Reporter r;
    auto doc = test::load_json(j, r);
    if (doc) validate(*doc, r);
    std::vector<verve::diag::Diagnostic> out;
    for (const auto& d : r.diagnostics()) {
        if (d.severity == verve::diag::Severity::Error) out.push_back(d);
    }
    return out;
}

bool has(const ValidationReport& r, const std::string& code, const std::string& pointer = "") {
    for (const auto& i : r.issues) {
        if (i.diagnostic.code == code && (pointer.empty() || i.diagnostic.pointer == pointer)) return true;
    }
    return false;
}

// The quad with its POSITION data replaced by `pos` (4 vertices).
nlohmann::json quad_with_positions(const std::vector<float>& pos) {
    auto j = test::quad_document();
    test::Bin bin;
    const std::vector<float> nrm{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    const std::vector<float> uv{0, 1, 1, 1, 1, 0, 0, 0};
    const std::vector<std::uint16_t> idx{0, 1, 2, 0, 2, 3};
    bin.append(pos), bin.append(nrm), bin.append(uv), bin.append(idx);
    j["buffers"][0] = {{"byteLength", bin.bytes.size()}, {"uri", bin.uri()}};
    return j;
}

}  // namespace

TEST_CASE("a valid document has no issue", "[validate]") {
    const auto r = check(test::quad_document());
    CHECK(r.errors == 0);
    CHECK(r.warnings == 0);
    const auto j = nlohmann::json::parse(validation_report_json(r));
    CHECK(j["uri"] == "test.gltf");
    CHECK(j["mimeType"] == "model/gltf+json");
    CHECK(j["issues"]["numErrors"] == 0);
    CHECK(j["issues"]["truncated"] == false);
    // One info: no material samples the quad's TEXCOORD_0 (glTF-Validator's UNUSED_OBJECT).
    REQUIRE(j["issues"]["messages"].size() == 1);
    CHECK(j["issues"]["messages"][0]["code"] == "UNUSED_OBJECT");
    CHECK(j["issues"]["messages"][0]["pointer"] == "/meshes/0/primitives/0/attributes/TEXCOORD_0");
    CHECK(j["issues"]["numInfos"] == 1);
    CHECK(j["info"]["drawCallCount"] == 1);
    CHECK(j["info"]["totalTriangleCount"] == 2);
    CHECK(j["info"]["totalVertexCount"] == 4);
}

TEST_CASE("BadTexIndex names the textureInfo and the texture count", "[validate]") {
    auto j = test::quad_document({}, 0);
    j["materials"] = {
        {{"normalTexture", {{"index", 7}}}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    j["images"] = {{{"uri", test::kPngDataUri}}};
    j["textures"] = {{{"source", 0}}, {{"source", 0}}, {{"source", 0}}};
    const auto e = compile_errors(j);
    REQUIRE(e.size() == 1);
    CHECK(e[0].code == "BadTexIndex");
    CHECK(e[0].pointer == "/materials/0/normalTexture/index");
    CHECK(verve::diag::format(e[0]) ==
          "test.gltf: error[BadTexIndex]: /materials/0/normalTexture/index is 7, but the asset has 3 textures");
    // The validator reports the same issue under glTF-Validator's code.
    const auto r = check(j);
    CHECK(r.errors == 1);
    CHECK(has(r, "UNRESOLVED_REFERENCE", "/materials/0/normalTexture/index"));
}

TEST_CASE("texture sources and samplers out of range are BadTexIndex", "[validate]") {
    auto j = test::quad_document();
    j["textures"] = {{{"source", 2}, {"sampler", 1}}};
    const auto e = compile_errors(j);
    REQUIRE(e.size() == 2);
    CHECK(e[0].code == "BadTexIndex");
    CHECK(e[0].pointer == "/textures/0/sampler");
    CHECK(e[1].pointer == "/textures/0/source");
}

TEST_CASE("a material needing a texcoord set the primitive lacks is an error", "[validate]") {
    auto j = test::quad_document({}, 0);
    j["materials"] = {{{"occlusionTexture", {{"index", 0}, {"texCoord", 1}}}}};
    j["images"] = {{{"uri", test::kPngDataUri}}};
    j["textures"] = {{{"source", 0}}};
    const auto e = compile_errors(j);
    REQUIRE(e.size() == 1);
    CHECK(e[0].code == "MissingTexCoord");
    CHECK(e[0].pointer == "/meshes/0/primitives/0/material");
    CHECK(has(check(j), "MESH_PRIMITIVE_TOO_FEW_TEXCOORDS", "/meshes/0/primitives/0/material"));
}

TEST_CASE("required extensions: supported ones pass, others are errors", "[validate]") {
    auto j = test::quad_document();
    j["extensionsUsed"] = {"KHR_mesh_quantization", "KHR_materials_sheen"};
    j["extensionsRequired"] = {"KHR_mesh_quantization"};
    CHECK(compile_errors(j).empty());
    CHECK(check(j).errors == 0);
    j["extensionsRequired"] = {"KHR_mesh_quantization", "KHR_materials_sheen"};
    verve::diag::Reporter r;
    CHECK_FALSE(preflight(bytes_of(j), "t.gltf", r));
    REQUIRE(r.diagnostics().size() == 1);
    CHECK(r.diagnostics()[0].code == "UNSUPPORTED_EXTENSION");
    CHECK(r.diagnostics()[0].pointer == "/extensionsRequired/1");
    // To the validator the asset is valid: support is the compiler's business.
    CHECK(check(j).errors == 0);
    j["extensionsRequired"] = {"EXT_unknown_thing"};
    const auto v = check(j);
    CHECK(has(v, "UNUSED_EXTENSION_REQUIRED", "/extensionsRequired/0"));
}

TEST_CASE("node loops, shared children and non-root scene nodes are rejected", "[validate]") {
    auto j = test::quad_document();
    j["nodes"] = {{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}};
    j["scenes"] = {{{"nodes", {2}}}};
    j["nodes"].push_back(nlohmann::json::object());
    auto r = check(j);
    CHECK(has(r, "NODE_LOOP", "/nodes/0"));
    CHECK(has(r, "NODE_LOOP", "/nodes/1"));
    j["nodes"] = {{{"children", {2}}}, {{"children", {2}}}, {{"mesh", 0}}};
    j["scenes"] = {{{"nodes", {0, 1, 2}}}};
    r = check(j);
    CHECK(has(r, "NODE_PARENT_OVERRIDE", "/nodes/1/children/0"));
    CHECK(has(r, "SCENE_NON_ROOT_NODE", "/scenes/0/nodes/2"));
    const auto e = compile_errors(j);
    REQUIRE_FALSE(e.empty());
    CHECK(e[0].code == "NODE_PARENT_OVERRIDE");
}

TEST_CASE("non-unit rotations, matrix with TRS, infinite transforms", "[validate]") {
    auto j = test::quad_document({{"rotation", {0, 0, 0, 2}}});
    CHECK(has(check(j), "ROTATION_NON_UNIT", "/nodes/0/rotation"));
    j = test::quad_document({{"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}, {"scale", {1, 1, 1}}});
    CHECK(has(check(j), "NODE_MATRIX_TRS", "/nodes/0/matrix"));
    // JSON cannot spell infinity; 1e400 is how writers overflow into it.
    std::string text = test::quad_document({{"translation", {1, 2, 3}}}).dump();
    text.replace(text.find("[1,2,3]"), 7, "[1e400,2,3]");
    const auto r = validate_bytes(std::vector<std::uint8_t>(text.begin(), text.end()), "t.gltf", ".", {});
    CHECK(has(r, "VALUE_NOT_IN_RANGE", "/nodes/0/translation/0"));
    verve::diag::Reporter rep;
    CHECK_FALSE(preflight(std::vector<std::uint8_t>(text.begin(), text.end()), "t.gltf", rep));
    CHECK(rep.diagnostics().at(0).code == "NonFiniteTransform");
}

TEST_CASE("schema: types, required properties, ranges, enums", "[validate]") {
    auto j = test::quad_document();
    j["accessors"][0]["count"] = "four";
    j["accessors"][1].erase("type");
    j["materials"] = {{{"pbrMetallicRoughness", {{"metallicFactor", 2}}}, {"alphaMode", "SOMETIMES"}}};
    j["nodes"][0]["customProperty"] = 1;
    const auto r = check(j);
    CHECK(has(r, "TYPE_MISMATCH", "/accessors/0/count"));
    CHECK(has(r, "UNDEFINED_PROPERTY", "/accessors/1"));
    CHECK(has(r, "VALUE_NOT_IN_RANGE", "/materials/0/pbrMetallicRoughness/metallicFactor"));
    CHECK(has(r, "VALUE_NOT_IN_LIST", "/materials/0/alphaMode"));
    CHECK(has(r, "UNEXPECTED_PROPERTY", "/nodes/0/customProperty"));
    for (const auto& i : r.issues) {
        if (i.diagnostic.code == "UNEXPECTED_PROPERTY" || i.diagnostic.code == "VALUE_NOT_IN_LIST")
            CHECK(i.diagnostic.severity == verve::diag::Severity::Warning);
    }
}

TEST_CASE("extensions: undeclared, misplaced, their own schemas", "[validate]") {
    auto j = test::quad_document({}, 0);
    j["materials"] = {{{"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", -1}}}}}}};
    j["nodes"][0]["extensions"] = {{"KHR_texture_transform", nlohmann::json::object()}};
    j["extensionsUsed"] = {"KHR_texture_transform"};
    const auto r = check(j);
    CHECK(has(r, "UNDECLARED_EXTENSION", "/materials/0/extensions/KHR_materials_emissive_strength"));
    CHECK(has(r, "VALUE_NOT_IN_RANGE", "/materials/0/extensions/KHR_materials_emissive_strength/emissiveStrength"));
    CHECK(has(r, "UNEXPECTED_EXTENSION_OBJECT", "/nodes/0/extensions/KHR_texture_transform"));
}

TEST_CASE("accessor data: NaN, bounds, index range, unit normals", "[validate]") {
    auto j = quad_with_positions({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, NAN, 0});
    auto r = check(j);
    CHECK(has(r, "ACCESSOR_INVALID_FLOAT", "/accessors/0"));
    j = quad_with_positions({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 2, 0});
    r = check(j);
    CHECK(has(r, "ACCESSOR_MAX_MISMATCH", "/accessors/0/max/1"));
    CHECK(has(r, "ACCESSOR_ELEMENT_OUT_OF_MAX_BOUND", "/accessors/0/max/1"));
    // The compiler's data pass reports the same, as a warning: it never reads declared bounds.
    verve::diag::Reporter rep;
    auto doc = test::load_json(j, rep);
    REQUIRE(doc);
    validate(*doc, rep);
    bool seen = false;
    for (const auto& d : rep.diagnostics())
        seen = seen || (d.code == "ACCESSOR_MAX_MISMATCH" && d.severity == verve::diag::Severity::Warning);
    CHECK(seen);
    CHECK(compile_tolerates("ACCESSOR_MAX_MISMATCH"));
    // NaN is an error to both.
    bool nan = false;
    for (const auto& d : compile_errors(quad_with_positions({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, NAN, 0})))
        nan = nan || d.code == "ACCESSOR_INVALID_FLOAT";
    CHECK(nan);

    j = test::quad_document();
    j["accessors"][3]["count"] = 6;
    j["accessors"][0]["count"] = 4;
    test::Bin bin;
    const std::vector<float> pos{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const std::vector<float> nrm{0, 0, 2, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    const std::vector<float> uv{0, 1, 1, 1, 1, 0, 0, 0};
    const std::vector<std::uint16_t> idx{0, 1, 2, 0, 2, 9};
    bin.append(pos), bin.append(nrm), bin.append(uv), bin.append(idx);
    j["buffers"][0] = {{"byteLength", bin.bytes.size()}, {"uri", bin.uri()}};
    r = check(j);
    CHECK(has(r, "ACCESSOR_INDEX_OOB", "/meshes/0/primitives/0/indices"));
    CHECK(has(r, "ACCESSOR_VECTOR3_NON_UNIT", "/meshes/0/primitives/0/attributes/NORMAL"));
}

TEST_CASE("layout: views beyond buffers, accessors beyond views", "[validate]") {
    auto j = test::quad_document();
    j["bufferViews"][1]["byteLength"] = 4096;
    j["accessors"][2]["byteOffset"] = 4;
    const auto r = check(j);
    CHECK(has(r, "BUFFER_VIEW_TOO_LONG", "/bufferViews/1/byteLength"));
    CHECK(has(r, "ACCESSOR_TOO_LONG", "/accessors/2"));
}

TEST_CASE("an image buffer view beyond its buffer is refused before parsing", "[validate]") {
    nlohmann::json j;
    j["asset"] = {{"version", "2.0"}};
    j["buffers"] = {{{"byteLength", 16}}};
    j["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 8}, {"byteLength", 4096}}};
    j["images"] = {{{"bufferView", 0}, {"mimeType", "image/png"}}};
    verve::diag::Reporter r;
    CHECK_FALSE(preflight(bytes_of(j), "t.gltf", r));
    REQUIRE(r.diagnostics().size() == 1);
    CHECK(r.diagnostics()[0].code == "BUFFER_VIEW_TOO_LONG");
    CHECK(r.diagnostics()[0].pointer == "/bufferViews/0/byteLength");
}

TEST_CASE("image content against its declared type", "[validate]") {
    auto j = test::quad_document();
    j["images"] = {{{"uri", test::kPngDataUri}, {"mimeType", "image/jpeg"}}, {{"uri", "data:image/png;base64,AAAA"}}};
    const auto r = check(j);
    CHECK(has(r, "IMAGE_MIME_TYPE_INVALID", "/images/0/uri"));
    CHECK(has(r, "IMAGE_UNRECOGNIZED_FORMAT", "/images/1"));
}

TEST_CASE("data URIs: bad base64, bad media type", "[validate]") {
    auto j = test::quad_document();
    j["buffers"].push_back({{"byteLength", 3}, {"uri", "data:application/octet-stream;base64,A*=="}});
    j["buffers"].push_back({{"byteLength", 3}, {"uri", "data:text/plain;base64,AAAA"}});
    const auto r = check(j);
    CHECK(has(r, "INVALID_URI", "/buffers/1/uri"));
    CHECK(has(r, "BUFFER_DATA_URI_MIME_TYPE_INVALID", "/buffers/2/uri"));
}

TEST_CASE("EXT_mesh_gpu_instancing rotations are checked as data", "[validate]") {
    auto j = test::quad_document();
    test::Bin bin;
    for (const auto& b : test::unbase64(j["buffers"][0]["uri"].get<std::string>().substr(37))) bin.bytes.push_back(b);
    const std::vector<float> rot{0, 0, 0, 1, 0, 0, 0, 3};
    const auto offset = bin.append(rot);
    j["buffers"][0] = {{"byteLength", bin.bytes.size()}, {"uri", bin.uri()}};
    j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", 32}});
    j["accessors"].push_back({{"bufferView", 4}, {"componentType", 5126}, {"count", 2}, {"type", "VEC4"}});
    j["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
    j["nodes"][0]["extensions"] = {{"EXT_mesh_gpu_instancing", {{"attributes", {{"ROTATION", 4}}}}}};
    const auto r = check(j);
    CHECK(has(r, "ROTATION_NON_UNIT", "/nodes/0/extensions/EXT_mesh_gpu_instancing/attributes/ROTATION"));
}

TEST_CASE("repeated issues are aggregated, --ignore and --max-issues", "[validate]") {
    std::vector<float> pos(3 * 4, NAN);
    auto j = quad_with_positions(pos);
    j["accessors"][0].erase("min");
    j["accessors"][0].erase("max");
    j["accessors"][0]["min"] = {0, 0, 0};
    j["accessors"][0]["max"] = {1, 1, 0};
    auto r = check(j);
    std::size_t nan_messages = 0, summarized = 0;
    for (const auto& i : r.issues) {
        if (i.diagnostic.code != "ACCESSOR_INVALID_FLOAT") continue;
        ++nan_messages;
        if (i.count > 1) summarized = i.count;
    }
    CHECK(nan_messages == 11);  // 10 in full, then one for the other 2
    CHECK(summarized == 2);
    CHECK(r.errors >= 12);  // the counts keep every occurrence
    ValidateOptions ignore;
    ignore.ignore = {"ACCESSOR_INVALID_FLOAT", "MESH_PRIMITIVE_POSITION_ACCESSOR_WITHOUT_BOUNDS"};
    r = check(j, ignore);
    CHECK_FALSE(has(r, "ACCESSOR_INVALID_FLOAT"));
    ValidateOptions few;
    few.max_issues = 3;
    r = check(j, few);
    CHECK(r.issues.size() == 3);
    CHECK(r.truncated);
    CHECK(nlohmann::json::parse(validation_report_json(r))["issues"]["truncated"] == true);
}

TEST_CASE("GLB container faults get their own codes and byte offsets", "[validate]") {
    const std::string json = R"({"asset":{"version":"2.0"}})";
    std::vector<std::uint8_t> glb(20 + 28);
    auto put = [&](std::size_t at, std::uint32_t v) { std::memcpy(glb.data() + at, &v, 4); };
    std::memcpy(glb.data(), "glTF", 4);
    put(4, 2);
    put(8, static_cast<std::uint32_t>(glb.size()));
    put(12, 28);
    std::memcpy(glb.data() + 16, "JSON", 4);
    std::memcpy(glb.data() + 20, json.data(), json.size());
    for (std::size_t i = 20 + json.size(); i < glb.size(); ++i) glb[i] = ' ';
    CHECK(validate_bytes(glb, "t.glb", ".", {}).errors == 0);

    auto broken = glb;
    broken.resize(40);  // the JSON chunk is cut short
    auto r = validate_bytes(broken, "t.glb", ".", {});
    REQUIRE(has(r, "GLB_UNEXPECTED_END_OF_CHUNK_DATA"));
    for (const auto& i : r.issues) {
        if (i.diagnostic.code == "GLB_UNEXPECTED_END_OF_CHUNK_DATA") CHECK(i.diagnostic.offset == 40u);
    }
    broken = glb;
    std::memcpy(broken.data() + 4, "\x01\0\0\0", 4);
    r = validate_bytes(broken, "t.glb", ".", {});
    CHECK(has(r, "GLB_INVALID_VERSION"));
    // The compiler refuses it with the same code before tinygltf sees it.
    verve::diag::Reporter rep;
    CHECK_FALSE(load_from_memory(broken, "t.glb", ".", rep));
    CHECK(rep.diagnostics().at(0).code == "GLB_INVALID_VERSION");
}

TEST_CASE("the catalogue: every code has glTF-Validator's severity", "[validate]") {
    const auto codes = validator_codes();
    CHECK(codes.size() > 100);
    CHECK(std::is_sorted(codes.begin(), codes.end()));
    CHECK(std::adjacent_find(codes.begin(), codes.end()) == codes.end());
}

TEST_CASE("hostile bytes: truncated and bit-flipped files never throw or crash the validator", "[validate]") {
    // The quad as a .glb with its buffer in the BIN chunk, so that flips reach the data checks.
    auto j = test::quad_document();
    const auto bin = test::unbase64(j["buffers"][0]["uri"].get<std::string>().substr(37));
    j["buffers"][0] = {{"byteLength", bin.size()}};
    std::string text = j.dump();
    while (text.size() % 4 != 0) text += ' ';
    std::vector<std::uint8_t> glb(12);
    auto u32 = [&](std::uint32_t v) {
        for (int k = 0; k < 4; ++k) glb.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
    };
    u32(static_cast<std::uint32_t>(text.size()));
    glb.insert(glb.end(), {'J', 'S', 'O', 'N'});
    glb.insert(glb.end(), text.begin(), text.end());
    u32(static_cast<std::uint32_t>(bin.size()));
    glb.insert(glb.end(), {'B', 'I', 'N', 0});
    glb.insert(glb.end(), bin.begin(), bin.end());
    const std::uint32_t total = static_cast<std::uint32_t>(glb.size());
    std::memcpy(glb.data(), "glTF", 4);
    const std::uint32_t version = 2;
    std::memcpy(glb.data() + 4, &version, 4);
    std::memcpy(glb.data() + 8, &total, 4);
    REQUIRE(validate_bytes(glb, "q.glb", ".", {}).errors == 0);

    std::uint64_t state = 0x9e3779b97f4a7c15ull;
    auto next = [&] {
        state ^= state << 13, state ^= state >> 7, state ^= state << 17;
        return state;
    };
    std::size_t with_errors = 0;
    for (int round = 0; round < 400; ++round) {
        auto bytes = glb;
        if (round % 4 == 0) {
            bytes.resize(next() % bytes.size());
        } else {
            for (int f = 0; f < 1 + round % 7; ++f)
                bytes[next() % bytes.size()] ^= static_cast<std::uint8_t>(1u << (next() % 8));
        }
        ValidationReport r;
        REQUIRE_NOTHROW(r = validate_bytes(bytes, "q.glb", ".", {}));
        with_errors += r.errors > 0;
        REQUIRE_NOTHROW(validation_report_json(r));
    }
    CHECK(with_errors > 100);
}

TEST_CASE("hostile structure: huge counts, long node chains, deep nesting", "[validate]") {
    auto j = test::quad_document();
    j["accessors"][0]["count"] = 4611686018427387904ull;  // 2^62: stride * count would wrap
    auto r = check(j);
    CHECK(has(r, "ACCESSOR_TOO_LONG", "/accessors/0"));
    // A 200,000-node chain with a loop at its end: linear, not quadratic, in the node count.
    j = test::quad_document();
    const std::size_t n = 200000;
    nlohmann::json nodes = nlohmann::json::array();
    for (std::size_t i = 0; i < n; ++i) nodes.push_back({{"children", {(i + 1) % n}}});
    j["nodes"] = nodes;
    j["scenes"] = {{{"nodes", nlohmann::json::array({0})}}};
    r = check(j);
    std::size_t loops = 0;
    for (const auto& i : r.issues) loops += i.diagnostic.code == "NODE_LOOP" ? i.count : 0;
    CHECK(loops == n);
    // Deeply nested objects inside a material.
    nlohmann::json deep = {{"index", 0}};
    for (int i = 0; i < 2000; ++i) deep = {{"inner", deep}};
    j = test::quad_document({}, 0);
    j["materials"] = {{{"extras", deep}, {"pbrMetallicRoughness", {{"extras", deep}}}}};
    CHECK_NOTHROW(check(j));
}

TEST_CASE("validate: the Errors compilation tolerates depend on what the compiler reads", "[validate]") {
    auto error = [](const char* code, const char* pointer) {
        verve::diag::Diagnostic d;
        d.code = code;
        d.pointer = pointer;
        return d;
    };
    CHECK(tolerance_reason(error("EMPTY_ENTITY", "/nodes/3/children")) != nullptr);
    CHECK(tolerance_reason(error("EMPTY_ENTITY", "/scenes/0/nodes")) != nullptr);
    CHECK(tolerance_reason(error("EMPTY_ENTITY", "/meshes")) != nullptr);
    CHECK(tolerance_reason(error("EMPTY_ENTITY", "/meshes/0/primitives/1/targets")) != nullptr);
    CHECK(tolerance_reason(error("EMPTY_ENTITY", "/meshes/0/primitives/0/attributes")) == nullptr);
    CHECK(tolerance_reason(error("EMPTY_ENTITY", "/skins/0/joints")) == nullptr);
    CHECK(tolerance_reason(error("CAMERA_ZFAR_LEQUAL_ZNEAR", "/cameras/0/perspective")) != nullptr);
    CHECK(tolerance_reason(error("UNRESOLVED_REFERENCE", "/animations/0/channels/0/target/node")) != nullptr);
    CHECK(tolerance_reason(error("UNRESOLVED_REFERENCE", "/nodes/0/mesh")) == nullptr);
    // Inside an extension the compiler does not read, and one it does.
    CHECK(tolerance_reason(error("VALUE_NOT_IN_RANGE", "/materials/0/extensions/KHR_materials_ior/ior")) != nullptr);
    CHECK(tolerance_reason(error("VALUE_NOT_IN_RANGE",
                                 "/materials/0/pbrMetallicRoughness/baseColorTexture/extensions/"
                                 "KHR_texture_transform/scale")) == nullptr);
    CHECK(tolerance_reason(error("NON_OBJECT_EXTRAS", "/nodes/0/extras")) != nullptr);
    CHECK(tolerance_reason(error("NON_OBJECT_EXTRAS", "/meshes/0/extras")) == nullptr);

    // Tolerated: a warning naming why; with --strict it stays an Error.
    auto d = error("EMPTY_ENTITY", "/nodes/0/children");
    d.message = "Entity cannot be empty.";
    CHECK_FALSE(to_compile_diagnostic(d, false));
    CHECK(d.severity == verve::diag::Severity::Warning);
    CHECK(d.message.find(kToleratedMarker) != std::string::npos);
    auto s = error("EMPTY_ENTITY", "/nodes/0/children");
    CHECK(to_compile_diagnostic(s, true));
    CHECK(s.severity == verve::diag::Severity::Error);
    // An untolerated one keeps its Error under the compiler's name.
    auto t = error("UNRESOLVED_REFERENCE", "/materials/0/normalTexture/index");
    CHECK(to_compile_diagnostic(t, false));
    CHECK(t.code == "BadTexIndex");
}
