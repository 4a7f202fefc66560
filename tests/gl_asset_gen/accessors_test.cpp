#include <catch2/catch.hpp>

#include "test_gltf.h"
#include "verve/gl_asset_gen/accessors.h"

using namespace verve::gl_asset_gen;
using verve::gl_asset_gen::test::Bin;

namespace {

Document doc_with(const Bin& bin, const nlohmann::json& views, const nlohmann::json& accessors) {
    nlohmann::json j;
    j["asset"] = {{"version", "2.0"}};
    j["buffers"] = {{{"byteLength", bin.bytes.size()}, {"uri", bin.uri()}}};
    j["bufferViews"] = views;
    j["accessors"] = accessors;
    verve::diag::Reporter r;
    auto d = test::load_json(j, r);
    REQUIRE(d);
    return std::move(*d);
}

// The same, parsed by tinygltf alone: a model the validator (which load runs first) would refuse,
// to test the reader's own checks behind it.
Document unvalidated_doc_with(const Bin& bin, const nlohmann::json& views, const nlohmann::json& accessors) {
    nlohmann::json j;
    j["asset"] = {{"version", "2.0"}};
    j["buffers"] = {{{"byteLength", bin.bytes.size()}, {"uri", bin.uri()}}};
    j["bufferViews"] = views;
    j["accessors"] = accessors;
    Document d;
    d.file = "test.gltf";
    tinygltf::TinyGLTF loader;
    std::string err, warn;
    const std::string text = j.dump();
    REQUIRE(loader.LoadASCIIFromString(&d.model, &err, &warn, text.c_str(), static_cast<unsigned>(text.size()), "."));
    return d;
}

}  // namespace

TEST_CASE("normalized integers follow the glTF formulas", "[accessors]") {
    Bin bin;
    bin.append(std::vector<std::int8_t>{-128, -127, 0, 127});
    bin.append(std::vector<std::uint16_t>{0, 32768, 65535, 1});
    const auto doc = doc_with(
        bin,
        {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 4}}, {{"buffer", 0}, {"byteOffset", 4}, {"byteLength", 8}}},
        {{{"bufferView", 0}, {"componentType", 5120}, {"normalized", true}, {"count", 4}, {"type", "SCALAR"}},
         {{"bufferView", 1}, {"componentType", 5123}, {"normalized", true}, {"count", 2}, {"type", "VEC2"}},
         {{"bufferView", 1}, {"componentType", 5123}, {"count", 4}, {"type", "SCALAR"}}});
    auto a = read_accessor(doc, 0, "/x");
    REQUIRE(a);
    CHECK(a->values == std::vector<float>{-1.0f, -1.0f, 0.0f, 1.0f});
    auto b = read_accessor(doc, 1, "/x");
    REQUIRE(b);
    CHECK(b->components == 2);
    CHECK(b->values[1] == Approx(32768.0 / 65535.0));
    CHECK(b->values[2] == 1.0f);
    auto c = read_accessor(doc, 2, "/x");  // not normalized: the integers themselves (KHR_mesh_quantization)
    REQUIRE(c);
    CHECK(c->values == std::vector<float>{0, 32768, 65535, 1});
}

TEST_CASE("byteStride interleaving and matrix column padding", "[accessors]") {
    Bin bin;
    // Two interleaved VEC3 floats with stride 24: a = (1,2,3),(7,8,9); b = (4,5,6),(10,11,12).
    bin.append(std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12});
    // A MAT2 of bytes: each 2-byte column padded to 4 bytes.
    bin.append(std::vector<std::uint8_t>{1, 2, 0, 0, 3, 4, 0, 0});
    const auto doc =
        doc_with(bin,
                 {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}, {"byteStride", 24}},
                  {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 8}}},
                 {{{"bufferView", 0}, {"componentType", 5126}, {"count", 2}, {"type", "VEC3"}},
                  {{"bufferView", 0}, {"byteOffset", 12}, {"componentType", 5126}, {"count", 2}, {"type", "VEC3"}},
                  {{"bufferView", 1}, {"componentType", 5121}, {"count", 1}, {"type", "MAT2"}}});
    auto a = read_accessor(doc, 0, "/x");
    auto b = read_accessor(doc, 1, "/x");
    auto m = read_accessor(doc, 2, "/x");
    REQUIRE(a);
    REQUIRE(b);
    REQUIRE(m);
    CHECK(a->values == std::vector<float>{1, 2, 3, 7, 8, 9});
    CHECK(b->values == std::vector<float>{4, 5, 6, 10, 11, 12});
    CHECK(m->values == std::vector<float>{1, 2, 3, 4});
}

TEST_CASE("sparse accessors, with and without a base buffer view", "[accessors]") {
    Bin bin;
    bin.append(std::vector<float>{1, 1, 1, 1});
    const auto oi = bin.append(std::vector<std::uint16_t>{3, 1});
    const auto ov = bin.append(std::vector<float>{9, 7});
    const nlohmann::json sparse = {
        {"count", 2}, {"indices", {{"bufferView", 1}, {"componentType", 5123}}}, {"values", {{"bufferView", 2}}}};
    const auto doc =
        doc_with(bin,
                 {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 16}},
                  {{"buffer", 0}, {"byteOffset", oi}, {"byteLength", 4}},
                  {{"buffer", 0}, {"byteOffset", ov}, {"byteLength", 8}}},
                 {{{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "SCALAR"}, {"sparse", sparse}},
                  {{"componentType", 5126}, {"count", 4}, {"type", "SCALAR"}, {"sparse", sparse}}});
    auto a = read_accessor(doc, 0, "/x");
    REQUIRE(a);
    CHECK(a->values == std::vector<float>{1, 7, 1, 9});
    auto b = read_accessor(doc, 1, "/x");
    REQUIRE(b);
    CHECK(b->values == std::vector<float>{0, 7, 0, 9});
}

TEST_CASE("bounds are checked before reading, with pointers", "[accessors]") {
    Bin bin;
    bin.append(std::vector<float>{1, 2, 3});
    const auto doc = unvalidated_doc_with(bin, {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 12}}},
                                          {{{"bufferView", 0}, {"componentType", 5126}, {"count", 2}, {"type", "VEC3"}},
                                           {{"bufferView", 4}, {"componentType", 5126}, {"count", 1}, {"type", "VEC3"}},
                                           {{"bufferView", 0},
                                            {"componentType", 5126},
                                            {"count", 1},
                                            {"type", "SCALAR"},
                                            {"sparse",
                                             {{"count", 1},
                                              {"indices", {{"bufferView", 0}, {"componentType", 5125}}},
                                              {"values", {{"bufferView", 0}}}}}}});
    auto a = read_accessor(doc, 0, "/meshes/0/primitives/0/attributes/POSITION");
    REQUIRE_FALSE(a);
    CHECK(a.error().code == "ACCESSOR_TOO_LONG");
    CHECK(a.error().pointer == "/accessors/0");
    auto b = read_accessor(doc, 1, "/x");
    REQUIRE_FALSE(b);
    CHECK(b.error().code == "UNRESOLVED_REFERENCE");
    CHECK(b.error().pointer == "/accessors/1/bufferView");
    auto c = read_accessor(doc, 7, "/meshes/0/primitives/0/attributes/NORMAL");
    REQUIRE_FALSE(c);
    CHECK(c.error().pointer == "/meshes/0/primitives/0/attributes/NORMAL");
    // The sparse index read from the float 1.0f bits is far out of range.
    auto d = read_accessor(doc, 2, "/x");
    REQUIRE_FALSE(d);
    CHECK(d.error().code == "ACCESSOR_SPARSE_INDEX_OOB");
}

TEST_CASE("index accessors must be unsigned integers", "[accessors]") {
    Bin bin;
    bin.append(std::vector<std::uint8_t>{0, 1, 2, 0});
    const auto doc = doc_with(bin, {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 4}}},
                              {{{"bufferView", 0}, {"componentType", 5121}, {"count", 3}, {"type", "SCALAR"}},
                               {{"bufferView", 0}, {"componentType", 5120}, {"count", 3}, {"type", "SCALAR"}}});
    auto a = read_indices(doc, 0, "/i");
    REQUIRE(a);
    CHECK(*a == std::vector<std::uint32_t>{0, 1, 2});
    auto b = read_indices(doc, 1, "/i");
    REQUIRE_FALSE(b);
    CHECK(b.error().code == "INVALID_INDEX_ACCESSOR");
}
