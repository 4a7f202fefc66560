// Compressed inputs (decompress.h): meshopt and Draco streams written here with the libraries'
// own encoders from geometry we know, decoded by gl_asset_gen, and compared with that geometry
// within the precision the encoding declares. Then every truncation and single-bit flip of the
// streams: an error naming the compressed view or primitive and its accessors, never a crash.
#include <meshoptimizer.h>

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/triangle_soup_mesh_builder.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "compressed_compare.h"
#include "test_gltf.h"
#include "verve/gl_asset_gen/accessors.h"
#include "verve/gl_asset_gen/output/compile.h"

using namespace verve::gl_asset_gen;
using namespace verve::gl_asset_gen::test;
using nlohmann::json;

namespace {

// A wavy n x n grid: positions, unit normals, unit tangents (w = +-1), UVs, u16 indices.
struct Grid {
    std::vector<float> pos, nrm, tan, uv;
    std::vector<std::uint16_t> idx;
    std::uint32_t vertices = 0;
};

Grid make_grid(int n) {
    Grid g;
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const double fx = x / double(n - 1), fy = y / double(n - 1);
            const double z = 0.2 * std::sin(6 * fx) * std::cos(5 * fy);
            g.pos.insert(g.pos.end(), {float(fx * 2 - 1), float(fy * 2 - 1), float(z)});
            double nx = -1.2 * std::cos(6 * fx) * std::cos(5 * fy), ny = std::sin(6 * fx) * std::sin(5 * fy), nz = 1;
            const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
            g.nrm.insert(g.nrm.end(), {float(nx / len), float(ny / len), float(nz / len)});
            const double tl = std::sqrt(1 + nx * nx / (len * len));
            g.tan.insert(g.tan.end(), {float(1 / tl), 0.0f, float(-nx / len / tl), (x % 2) ? 1.0f : -1.0f});
            g.uv.insert(g.uv.end(), {float(fx * 3.5), float(fy * 0.25 + 1e-3 * x)});
        }
    for (int y = 0; y + 1 < n; ++y)
        for (int x = 0; x + 1 < n; ++x) {
            const auto a = std::uint16_t(y * n + x), b = std::uint16_t(a + 1), c = std::uint16_t(a + n),
                       d = std::uint16_t(a + n + 1);
            g.idx.insert(g.idx.end(), {a, b, d, a, d, c});
        }
    g.vertices = std::uint32_t(n * n);
    return g;
}

// The grid's triangles as a reference (world = identity).
std::vector<Triangle> reference_triangles(const Grid& g) {
    std::vector<Triangle> out;
    for (std::size_t t = 0; t < g.idx.size(); t += 3) {
        Triangle tri;
        for (std::size_t k = 0; k < 3; ++k)
            for (std::size_t c = 0; c < 3; ++c) {
                tri[k].p[c] = g.pos[g.idx[t + k] * 3u + c];
                tri[k].n[c] = g.nrm[g.idx[t + k] * 3u + c];
            }
        out.push_back(tri);
    }
    return out;
}

template <class T>
std::vector<std::uint8_t> bytes_of(const std::vector<T>& v);

// min and max of 3-component positions (glTF requires them on POSITION accessors).
json bounds(const std::vector<float>& p) {
    json lo = {p[0], p[1], p[2]}, hi = lo;
    for (std::size_t i = 0; i < p.size(); ++i) {
        lo[i % 3] = std::min(lo[i % 3].get<float>(), p[i]);
        hi[i % 3] = std::max(hi[i % 3].get<float>(), p[i]);
    }
    return {{"min", lo}, {"max", hi}};
}

template <class T>
std::vector<std::uint8_t> bytes_of(const std::vector<T>& v) {
    std::vector<std::uint8_t> b(v.size() * sizeof(T));
    std::memcpy(b.data(), v.data(), b.size());
    return b;
}

enum class Fallback { None, Marked, Garbage };

json uv_max(const Grid& g) {
    float u = -INFINITY, v = -INFINITY;
    for (std::size_t i = 0; i < g.uv.size(); i += 2) {
        u = std::max(u, g.uv[i]);
        v = std::max(v, g.uv[i + 1]);
    }
    return {u, v};
}

struct MeshoptAsset {
    json j;
    std::vector<std::uint8_t> compressed;                   // buffer 0
    std::vector<std::size_t> stream_offset, stream_length;  // per compressed view
};

// The grid with every view meshopt-compressed: POSITION float (ATTRIBUTES), NORMAL int8
// OCTAHEDRAL, TANGENT int16 OCTAHEDRAL, TEXCOORD_0 EXPONENTIAL, indices TRIANGLES (u16); a
// second primitive over the same vertices with INDICES (u32); a QUATERNION view read by an
// accessor no primitive uses.
MeshoptAsset meshopt_asset(const Grid& g, const char* ext, Fallback fallback) {
    MeshoptAsset a;
    const std::size_t n = g.vertices;
    struct View {
        std::vector<std::uint8_t> raw;
        std::size_t stride, count;
        const char* mode;
        const char* filter;
    };
    std::vector<View> views;
    views.push_back({bytes_of(g.pos), 12, n, "ATTRIBUTES", nullptr});
    std::vector<std::int8_t> oct(n * 4);
    std::vector<float> nrm4;  // the filter encodes 4 floats per element
    for (std::size_t v = 0; v < n; ++v) nrm4.insert(nrm4.end(), {g.nrm[v * 3], g.nrm[v * 3 + 1], g.nrm[v * 3 + 2], 0});
    meshopt_encodeFilterOct(oct.data(), n, 4, 8, nrm4.data());
    views.push_back({bytes_of(oct), 4, n, "ATTRIBUTES", "OCTAHEDRAL"});
    std::vector<std::int16_t> oct16(n * 4);
    meshopt_encodeFilterOct(oct16.data(), n, 8, 12, g.tan.data());
    views.push_back({bytes_of(oct16), 8, n, "ATTRIBUTES", "OCTAHEDRAL"});
    std::vector<std::uint32_t> expo(n * 2);
    meshopt_encodeFilterExp(expo.data(), n, 8, 15, g.uv.data());
    views.push_back({bytes_of(expo), 8, n, "ATTRIBUTES", "EXPONENTIAL"});
    views.push_back({bytes_of(g.idx), 2, g.idx.size(), "TRIANGLES", nullptr});
    std::vector<std::uint32_t> idx32(g.idx.begin(), g.idx.end());
    views.push_back({bytes_of(idx32), 4, idx32.size(), "INDICES", nullptr});
    std::vector<float> quats;
    for (int i = 0; i < 16; ++i) {
        const double h = 0.1 * i;
        quats.insert(quats.end(), {float(std::sin(h) * 0.6), float(std::sin(h) * 0.8), 0.0f, float(std::cos(h))});
    }
    std::vector<std::int16_t> q(16 * 4);
    meshopt_encodeFilterQuat(q.data(), 16, 8, 12, quats.data());
    views.push_back({bytes_of(q), 8, 16, "ATTRIBUTES", "QUATERNION"});

    Bin plain;  // the fallback buffer's real contents (or garbage)
    json jviews = json::array();
    for (auto& v : views) {
        std::vector<std::uint8_t> enc;
        if (std::string(v.mode) == "ATTRIBUTES") {
            enc.resize(meshopt_encodeVertexBufferBound(v.count, v.stride));
            enc.resize(meshopt_encodeVertexBuffer(enc.data(), enc.size(), v.raw.data(), v.count, v.stride));
        } else if (std::string(v.mode) == "TRIANGLES") {
            enc.resize(meshopt_encodeIndexBufferBound(v.count, n));
            if (v.stride == 2) {
                std::vector<std::uint32_t> i32(v.count);
                for (std::size_t k = 0; k < v.count; ++k) i32[k] = g.idx[k];
                enc.resize(meshopt_encodeIndexBuffer(enc.data(), enc.size(), i32.data(), v.count));
            }
        } else {
            enc.resize(meshopt_encodeIndexSequenceBound(v.count, n));
            enc.resize(meshopt_encodeIndexSequence(enc.data(), enc.size(), idx32.data(), v.count));
        }
        while (a.compressed.size() % 4) a.compressed.push_back(0);
        a.stream_offset.push_back(a.compressed.size());
        a.stream_length.push_back(enc.size());
        a.compressed.insert(a.compressed.end(), enc.begin(), enc.end());
        std::vector<std::uint8_t> fb = v.raw;
        if (fallback == Fallback::Garbage) std::fill(fb.begin(), fb.end(), std::uint8_t{0x7f});
        const std::size_t at = plain.append(fb);
        json e = {{"buffer", 0},
                  {"byteOffset", a.stream_offset.back()},
                  {"byteLength", enc.size()},
                  {"byteStride", v.stride},
                  {"count", v.count},
                  {"mode", v.mode}};
        if (v.filter) e["filter"] = v.filter;
        json view = {{"buffer", 1}, {"byteOffset", at}, {"byteLength", v.raw.size()}, {"extensions", {{ext, e}}}};
        if (std::string(v.mode) == "ATTRIBUTES") view["byteStride"] = v.stride;
        jviews.push_back(view);
    }
    json& j = a.j;
    j["asset"] = {{"version", "2.0"}};
    j["extensionsUsed"] = {ext, "KHR_mesh_quantization"};
    j["extensionsRequired"] = {ext, "KHR_mesh_quantization"};
    Bin c;
    c.bytes = a.compressed;
    json fb = {{"byteLength", plain.bytes.size()}};
    if (fallback == Fallback::Marked) fb["extensions"] = {{ext, {{"fallback", true}}}};
    if (fallback == Fallback::Garbage) fb["uri"] = plain.uri();
    j["buffers"] = {{{"byteLength", c.bytes.size()}, {"uri", c.uri()}}, fb};
    j["bufferViews"] = jviews;
    j["accessors"] = {
        {{"bufferView", 0},
         {"componentType", 5126},
         {"count", n},
         {"type", "VEC3"},
         {"min", bounds(g.pos)["min"]},
         {"max", bounds(g.pos)["max"]}},
        {{"bufferView", 1}, {"componentType", 5120}, {"normalized", true}, {"count", n}, {"type", "VEC3"}},
        {{"bufferView", 2}, {"componentType", 5122}, {"normalized", true}, {"count", n}, {"type", "VEC4"}},
        // Bounds of the original UVs: exact for the fallback, not for the EXPONENTIAL decode (the
        // extension allows it; the decoder re-bounds the accessor so validate() accepts it).
        {{"bufferView", 3},
         {"componentType", 5126},
         {"count", n},
         {"type", "VEC2"},
         {"min", {0, 0}},
         {"max", uv_max(g)}},
        {{"bufferView", 4}, {"componentType", 5123}, {"count", g.idx.size()}, {"type", "SCALAR"}},
        {{"bufferView", 5}, {"componentType", 5125}, {"count", g.idx.size()}, {"type", "SCALAR"}},
        {{"bufferView", 6}, {"componentType", 5122}, {"normalized", true}, {"count", 16}, {"type", "VEC4"}}};
    const json attrs = {{"POSITION", 0}, {"NORMAL", 1}, {"TANGENT", 2}, {"TEXCOORD_0", 3}};
    j["meshes"] = {
        {{"primitives", {{{"attributes", attrs}, {"indices", 4}}, {{"attributes", attrs}, {"indices", 5}}}}}};
    j["nodes"] = {{{"mesh", 0}}};
    j["scenes"] = {{{"nodes", {0}}}};
    j["scene"] = 0;
    return a;
}

// `base` with buffer 0's bytes replaced by `buffer` (a damaged stream), loaded: a failed decode
// must be an error with a pointer, and whatever decodes goes through compile() like plain data
// (never a crash). Returns whether it loaded.
bool load_damaged(const json& base, std::vector<std::uint8_t> buffer) {
    json j = base;
    Bin bin;
    bin.bytes = std::move(buffer);
    j["buffers"][0]["uri"] = bin.uri();
    verve::diag::Reporter r;
    auto doc = load_json(j, r);
    if (!doc) {
        REQUIRE(r.has_errors());
        CHECK(!r.diagnostics().front().pointer.empty());
        return false;
    }
    Options o;
    o.optimize = false;
    (void)compile(*doc, o, r);
    return true;
}

// A .glb of `j` whose BIN chunk is `bin` (buffer 0 then has no uri).
std::vector<std::uint8_t> glb(json j, const std::vector<std::uint8_t>& bin) {
    j["buffers"][0].erase("uri");
    j["buffers"][0]["byteLength"] = bin.size();
    std::string text = j.dump();
    while (text.size() % 4) text.push_back(' ');
    std::vector<std::uint8_t> b = bin;
    while (b.size() % 4) b.push_back(0);
    std::vector<std::uint8_t> out(12);
    auto u32 = [&out](std::uint32_t v) {
        const auto at = out.size();
        out.resize(at + 4);
        std::memcpy(out.data() + at, &v, 4);
    };
    std::memcpy(out.data(), "glTF", 4);
    const std::uint32_t two = 2;
    std::memcpy(out.data() + 4, &two, 4);
    u32(std::uint32_t(text.size()));
    out.insert(out.end(), {'J', 'S', 'O', 'N'});
    out.insert(out.end(), text.begin(), text.end());
    u32(std::uint32_t(b.size()));
    out.insert(out.end(), {'B', 'I', 'N', 0});
    out.insert(out.end(), b.begin(), b.end());
    const auto total = std::uint32_t(out.size());
    std::memcpy(out.data() + 8, &total, 4);
    return out;
}

std::string first_error(const verve::diag::Reporter& r) {
    for (const auto& d : r.diagnostics())
        if (d.severity == verve::diag::Severity::Error) return d.code;
    return "";
}

void check_decoded_grid(const Document& doc, const Grid& g) {
    // Attributes within the precision of their encoding, read back through the accessors.
    auto read = [&](int a) { return read_accessor(doc, a, "/test").value().values; };
    const auto pos = read(0), nrm = read(1), tan = read(2), uv = read(3), q = read(6);
    REQUIRE(pos == g.pos);  // float ATTRIBUTES without a filter are lossless
    for (std::size_t v = 0; v < g.vertices; ++v) {
        for (std::size_t c = 0; c < 3; ++c) {
            CHECK(std::abs(nrm[v * 3 + c] - g.nrm[v * 3 + c]) < 0.02);  // 8-bit octahedral
            CHECK(std::abs(tan[v * 4 + c] - g.tan[v * 4 + c]) < 2e-3);  // 12-bit octahedral
        }
        CHECK(tan[v * 4 + 3] == g.tan[v * 4 + 3]);
        // 15-bit mantissa, the exponent shared by the element's components.
        const double scale = std::max(std::abs(g.uv[v * 2]), std::abs(g.uv[v * 2 + 1]));
        for (std::size_t c = 0; c < 2; ++c) CHECK(std::abs(uv[v * 2 + c] - g.uv[v * 2 + c]) <= scale * 1e-4);
    }
    for (int i = 0; i < 16; ++i) {
        const double h = 0.1 * i;
        const double ref[4] = {std::sin(h) * 0.6, std::sin(h) * 0.8, 0, std::cos(h)};
        // q and -q are the same rotation.
        double same = 0, flipped = 0;
        for (int c = 0; c < 4; ++c) {
            same = std::max(same, std::abs(q[i * 4 + c] - ref[c]));
            flipped = std::max(flipped, std::abs(q[i * 4 + c] + ref[c]));
        }
        CHECK(std::min(same, flipped) < 2e-3);  // 12-bit quaternion
    }
    // TRIANGLES may rotate each triangle's corners (winding kept); INDICES is exact.
    const auto i16 = read_indices(doc, 4, "/test").value(), i32 = read_indices(doc, 5, "/test").value();
    REQUIRE(i16.size() == g.idx.size());
    for (std::size_t t = 0; t < i16.size(); t += 3) {
        bool same = false;
        for (std::size_t rot = 0; rot < 3; ++rot)
            same = same || (i16[t] == g.idx[t + rot] && i16[t + 1] == g.idx[t + (rot + 1) % 3] &&
                            i16[t + 2] == g.idx[t + (rot + 2) % 3]);
        CHECK(same);
    }
    CHECK(std::equal(i32.begin(), i32.end(), g.idx.begin(), g.idx.end()));
}

void check_compiles_to_grid(const Document& doc, const Grid& g) {
    verve::diag::Reporter r;
    const auto got = triangles_of(compile_unoptimized(doc, r));
    auto ref = reference_triangles(g);
    const auto twice = ref;
    ref.insert(ref.end(), twice.begin(), twice.end());  // two primitives over the same grid
    REQUIRE(got.size() == ref.size());
    const Match m = match_triangles(got, ref, 1e-6, 0.02);
    CHECK(m.unmatched == 0);
}

}  // namespace

TEST_CASE("meshopt: every mode and filter decodes, with and without fallback buffers, EXT and KHR",
          "[decompress][meshopt]") {
    const Grid g = make_grid(9);
    for (const char* ext : {"EXT_meshopt_compression", "KHR_meshopt_compression"}) {
        for (Fallback fb : {Fallback::None, Fallback::Marked, Fallback::Garbage}) {
            INFO(ext << " fallback " << int(fb));
            const MeshoptAsset a = meshopt_asset(g, ext, fb);
            verve::diag::Reporter r;
            auto doc = load_json(a.j, r);
            INFO(first_error(r));
            REQUIRE(doc);
            check_decoded_grid(*doc, g);
            check_compiles_to_grid(*doc, g);
            // The same in a .glb: the compressed data in the BIN chunk, the placeholder at index 1.
            verve::diag::Reporter rb;
            auto bdoc = load_from_memory(glb(a.j, a.compressed), "test.glb", ".", rb);
            REQUIRE(bdoc);
            check_decoded_grid(*bdoc, g);
        }
    }
}

TEST_CASE("meshopt: parameters that break the extension's rules are errors at the view", "[decompress][meshopt]") {
    const Grid g = make_grid(5);
    const MeshoptAsset a = meshopt_asset(g, "EXT_meshopt_compression", Fallback::None);
    const std::string ext = "/bufferViews/1/extensions/EXT_meshopt_compression";
    const std::vector<std::pair<std::string, json>> cases = {
        {"/byteStride", 6},  {"/byteStride", 12},       {"/count", 1u << 30},
        {"/mode", "STRIPS"}, {"/filter", "COLOR"},      {"/filter", "QUATERNION"},
        {"/buffer", 7},      {"/byteOffset", 1u << 30}, {"/byteLength", 1u << 30},
        {"/buffer", 1}};
    for (const auto& [key, value] : cases) {
        json j = a.j;
        j["bufferViews"][1]["extensions"]["EXT_meshopt_compression"][key.substr(1)] = value;
        verve::diag::Reporter r;
        INFO(key << " = " << value.dump());
        CHECK_FALSE(load_json(j, r));
        REQUIRE(r.has_errors());
        // Either validate() or the decoder (which then names the accessors) catches it first.
        const auto& d = r.diagnostics().front();
        INFO(verve::diag::format(d));
        CHECK(d.pointer.rfind(ext, 0) == 0);
        if (d.code.rfind("Meshopt", 0) == 0) CHECK(d.message.find("/accessors/1") != std::string::npos);
    }
    // KHR_meshopt_compression's COLOR filter and codec version 1: a clear "unsupported".
    json j = meshopt_asset(g, "KHR_meshopt_compression", Fallback::None).j;
    j["bufferViews"][1]["extensions"]["KHR_meshopt_compression"]["filter"] = "COLOR";
    verve::diag::Reporter r;
    CHECK_FALSE(load_json(j, r));
    CHECK(first_error(r) == "MeshoptUnsupported");
}

TEST_CASE("meshopt: every truncation and bit flip of every stream is an error or a valid decode, never a crash",
          "[decompress][meshopt][robustness]") {
    const Grid g = make_grid(4);
    const MeshoptAsset a = meshopt_asset(g, "EXT_meshopt_compression", Fallback::None);
    std::size_t errors = 0, runs = 0;
    for (std::size_t view = 0; view < a.stream_offset.size(); ++view) {
        const std::string ext = "/bufferViews/" + std::to_string(view) + "/extensions/EXT_meshopt_compression";
        // Truncations: always an error naming the view.
        for (std::size_t len = 1; len < a.stream_length[view]; ++len) {  // 0 breaks the schema
            json j = a.j;
            j["bufferViews"][view]["extensions"]["EXT_meshopt_compression"]["byteLength"] = len;
            verve::diag::Reporter r;
            CHECK_FALSE(load_json(j, r));
            REQUIRE(r.has_errors());
            CHECK(r.diagnostics().front().code == "MeshoptDecodeFailed");
            CHECK(r.diagnostics().front().pointer == ext);
            CHECK(r.diagnostics().front().message.find("/accessors/") != std::string::npos);
        }
        // Bit flips: decode or fail; whatever decodes is validated like plain data by compile().
        for (std::size_t byte = 0; byte < a.stream_length[view]; ++byte) {
            for (int bit = 0; bit < 8; ++bit) {
                std::vector<std::uint8_t> c = a.compressed;
                c[a.stream_offset[view] + byte] ^= std::uint8_t(1u << bit);
                ++runs;
                if (!load_damaged(a.j, std::move(c))) ++errors;
            }
        }
    }
    INFO(errors << " of " << runs << " flipped streams failed to decode");
    CHECK(runs > 0);
}

namespace {

struct DracoAsset {
    json j;
    std::vector<std::uint8_t> stream;
    std::uint32_t points = 0;
};

// The grid (positions, normals, UVs) Draco-encoded with `bits` position quantisation, as a
// glTF without fallback data (no bufferView on any accessor).
DracoAsset draco_asset(const Grid& g, int bits, int method) {
    draco::TriangleSoupMeshBuilder b;
    const auto faces = int(g.idx.size() / 3);
    b.Start(faces);
    const int pa = b.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
    const int na = b.AddAttribute(draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32);
    const int ta = b.AddAttribute(draco::GeometryAttribute::TEX_COORD, 2, draco::DT_FLOAT32);
    for (int f = 0; f < faces; ++f) {
        const std::size_t i0 = g.idx[f * 3u], i1 = g.idx[f * 3u + 1], i2 = g.idx[f * 3u + 2];
        b.SetAttributeValuesForFace(pa, draco::FaceIndex(f), &g.pos[i0 * 3], &g.pos[i1 * 3], &g.pos[i2 * 3]);
        b.SetAttributeValuesForFace(na, draco::FaceIndex(f), &g.nrm[i0 * 3], &g.nrm[i1 * 3], &g.nrm[i2 * 3]);
        b.SetAttributeValuesForFace(ta, draco::FaceIndex(f), &g.uv[i0 * 2], &g.uv[i1 * 2], &g.uv[i2 * 2]);
    }
    std::unique_ptr<draco::Mesh> mesh = b.Finalize();
    draco::Encoder enc;
    enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, bits);
    enc.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, 10);
    enc.SetAttributeQuantization(draco::GeometryAttribute::TEX_COORD, 12);
    enc.SetEncodingMethod(method);
    draco::EncoderBuffer out;
    REQUIRE(enc.EncodeMeshToBuffer(*mesh, &out).ok());
    DracoAsset a;
    a.stream.assign(out.data(), out.data() + out.size());
    json lo = json::array(), hi = json::array();
    // The accessors' count is the decoded stream's (the encoder may split or merge points).
    draco::DecoderBuffer in;
    in.Init(out.data(), out.size());
    draco::Decoder dec;
    auto decoded = dec.DecodeMeshFromBuffer(&in);
    REQUIRE(decoded.ok());
    a.points = decoded.value()->num_points();
    {
        // Bounds of the decoded (quantised) positions: validate() checks min/max against them.
        const draco::PointAttribute* p = decoded.value()->GetNamedAttribute(draco::GeometryAttribute::POSITION);
        std::array<float, 3> mn{INFINITY, INFINITY, INFINITY}, mx{-INFINITY, -INFINITY, -INFINITY};
        for (std::uint32_t i = 0; i < a.points; ++i) {
            float v[3];
            p->ConvertValue<float>(p->mapped_index(draco::PointIndex(i)), 3, v);
            for (int c = 0; c < 3; ++c) {
                mn[c] = std::min(mn[c], v[c]);
                mx[c] = std::max(mx[c], v[c]);
            }
        }
        lo = {mn[0], mn[1], mn[2]};
        hi = {mx[0], mx[1], mx[2]};
    }
    Bin bin;
    bin.bytes = a.stream;
    json& j = a.j;
    j["asset"] = {{"version", "2.0"}};
    j["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    j["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    j["buffers"] = {{{"byteLength", a.stream.size()}, {"uri", bin.uri()}}};
    j["bufferViews"] = {{{"buffer", 0}, {"byteLength", a.stream.size()}}};
    j["accessors"] = {{{"componentType", 5125}, {"count", faces * 3}, {"type", "SCALAR"}},
                      {{"componentType", 5126}, {"count", a.points}, {"type", "VEC3"}, {"min", lo}, {"max", hi}},
                      {{"componentType", 5126}, {"count", a.points}, {"type", "VEC3"}},
                      {{"componentType", 5126}, {"count", a.points}, {"type", "VEC2"}}};
    const json ext = {{"bufferView", 0},
                      {"attributes",
                       {{"POSITION", mesh->attribute(pa)->unique_id()},
                        {"NORMAL", mesh->attribute(na)->unique_id()},
                        {"TEXCOORD_0", mesh->attribute(ta)->unique_id()}}}};
    j["meshes"] = {{{"primitives",
                     {{{"attributes", {{"POSITION", 1}, {"NORMAL", 2}, {"TEXCOORD_0", 3}}},
                       {"indices", 0},
                       {"extensions", {{"KHR_draco_mesh_compression", ext}}}}}}}};
    j["nodes"] = {{{"mesh", 0}}};
    j["scenes"] = {{{"nodes", {0}}}};
    j["scene"] = 0;
    return a;
}

}  // namespace

TEST_CASE("Draco: a stream of ours decodes to the encoded triangles within its quantisation", "[decompress][draco]") {
    // 100 x 100: 19,602 faces, more than one chunk of the face conversion (16,384 faces).
    for (int n : {9, 100}) {
        const Grid g = make_grid(n);
        for (int method : {draco::MESH_SEQUENTIAL_ENCODING, draco::MESH_EDGEBREAKER_ENCODING}) {
            INFO("grid " << n << ", method " << method);
            const DracoAsset a = draco_asset(g, 14, method);
            verve::diag::Reporter r;
            auto doc = load_json(a.j, r);
            INFO(first_error(r));
            REQUIRE(doc);
            const auto got = triangles_of(compile_unoptimized(*doc, r));
            const auto ref = reference_triangles(g);
            REQUIRE(got.size() == ref.size());
            // 14 bits over the grid's 2-unit extent; normals 10 bits (octahedral).
            const Match m = match_triangles(got, ref, 2.0 / (1 << 14) + 1e-6, 0.01);
            CHECK(m.unmatched == 0);
            CHECK(m.max_position_error <= 2.0 / (1 << 14));
        }
    }
}

TEST_CASE("Draco: counts, ids and attributes that disagree with the stream are errors at the accessor",
          "[decompress][draco]") {
    const Grid g = make_grid(4);
    const DracoAsset a = draco_asset(g, 12, draco::MESH_EDGEBREAKER_ENCODING);
    auto run = [](const json& j) {
        verve::diag::Reporter r;
        CHECK_FALSE(load_json(j, r));
        REQUIRE(r.has_errors());
        return r.diagnostics().front();
    };
    json j = a.j;
    for (int k = 1; k <= 3; ++k) j["accessors"][k]["count"] = a.points + 1;
    auto d = run(j);
    CHECK(d.code == "DracoCountMismatch");
    CHECK(
        (d.pointer == "/accessors/1/count" || d.pointer == "/accessors/2/count" || d.pointer == "/accessors/3/count"));
    j = a.j;
    j["accessors"][0]["count"] = 3;
    CHECK(run(j).pointer == "/accessors/0/count");
    j = a.j;
    j["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["attributes"]["NORMAL"] = 9;
    d = run(j);
    CHECK(d.code == "DracoAttributeMissing");
    CHECK(d.pointer == "/meshes/0/primitives/0/extensions/KHR_draco_mesh_compression/attributes/NORMAL");
    j = a.j;
    j["accessors"][3]["type"] = "VEC3";  // TEXCOORD_0 with 3 components: Draco's has 2
    d = run(j);
    CHECK((d.code == "DracoCountMismatch" || d.code == "MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT"));
    j = a.j;
    j["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"] = 4;
    CHECK(run(j).code == "UNRESOLVED_REFERENCE");
}

TEST_CASE("Draco: every truncation and bit flip is an error naming the accessors, or a valid decode",
          "[decompress][draco][robustness]") {
    const Grid g = make_grid(4);
    for (int method : {draco::MESH_SEQUENTIAL_ENCODING, draco::MESH_EDGEBREAKER_ENCODING}) {
        const DracoAsset a = draco_asset(g, 12, method);
        const std::string ext = "/meshes/0/primitives/0/extensions/KHR_draco_mesh_compression";
        for (std::size_t len = 1; len < a.stream.size(); ++len) {
            json j = a.j;
            j["bufferViews"][0]["byteLength"] = len;
            verve::diag::Reporter r;
            auto doc = load_json(j, r);
            if (doc) {  // a prefix that still decodes must then be caught by the counts
                FAIL("truncated to " << len << " bytes, the stream still loaded");
            }
            REQUIRE(r.has_errors());
            const auto& d = r.diagnostics().front();
            INFO(verve::diag::format(d));
            CHECK((d.pointer == ext || d.pointer.rfind("/accessors/", 0) == 0));
            if (d.pointer == ext) CHECK(d.message.find("/accessors/") != std::string::npos);
        }
        for (std::size_t byte = 0; byte < a.stream.size(); ++byte) {
            for (int bit = 0; bit < 8; ++bit) {
                std::vector<std::uint8_t> c = a.stream;
                c[byte] ^= std::uint8_t(1u << bit);
                (void)load_damaged(a.j, std::move(c));
            }
        }
    }
}
