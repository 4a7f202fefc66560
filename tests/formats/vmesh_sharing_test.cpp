// vmesh 1.2 sharing (docs/formats/vmesh.md, "Shared texture data", "Shared geometry"): textures whose
// stored data are equal are stored once, the later records pointing at the earlier one's range;
// a record that points anywhere else, or shares data it does not match, is an error at the field.
#include <catch2/catch.hpp>

#include <set>

#include "repair_checksums.h"
#include "samples.h"
#include "verve/formats/bytes.h"
#include "verve/formats/vmesh.h"

using namespace verve;

namespace {

// The file offset of texture record `i` (TEXR) and the TEXD payload size.
struct TexrAt {
    std::uint64_t record = 0;
    std::uint64_t texd_size = 0;
};
TexrAt texr_at(const std::vector<std::uint8_t>& bytes, std::size_t i) {
    auto parsed = fmt::parse_container(bytes, vmesh::kMagic, vmesh::kVersion.major);
    REQUIRE(parsed);
    const fmt::ChunkView* texr = parsed->find(fmt::fourcc("TEXR"));
    const fmt::ChunkView* texd = parsed->find(fmt::fourcc("TEXD"));
    REQUIRE(texr);
    REQUIRE(texd);
    return {texr->offset + 48 * i, texd->payload.size()};
}

std::uint32_t get_u32(const std::vector<std::uint8_t>& b, std::uint64_t at) {
    return b[at] | (b[at + 1] << 8) | (b[at + 2] << 16) | (std::uint32_t{b[at + 3]} << 24);
}
void set_u32(std::vector<std::uint8_t>& b, std::uint64_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) b[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
}

// Changes field `field` (byte offset in the record) of texture record `i` and reads the result.
fmt::Result<vmesh::Mesh> read_with(std::vector<std::uint8_t> bytes, std::size_t i, std::uint32_t field,
                                   std::uint32_t value) {
    set_u32(bytes, texr_at(bytes, i).record + field, value);
    samples::repair_checksums(bytes);
    return vmesh::read(bytes);
}

}  // namespace

TEST_CASE("shared texture data: equal data are stored once, in a 1.2 file that reads back canonical", "[textures]") {
    const vmesh::Mesh mesh = samples::shared_texture_sample_mesh();
    CHECK(vmesh::shared_texture_data(mesh) == std::vector<std::int32_t>{-1, -1, 0, -1, 3});
    auto bytes = vmesh::write(mesh);
    REQUIRE(bytes);
    CHECK((*bytes)[6] == vmesh::kMinorShared);
    // A model without equal textures is still written as 1.1.
    auto separate = vmesh::write(samples::encoded_texture_sample_mesh());
    REQUIRE(separate);
    CHECK((*separate)[6] == vmesh::kMinorBase);
    // Records 2 and 4 point at records 0 and 3.
    for (auto [sharer, owner] : {std::pair{2, 0}, std::pair{4, 3}}) {
        const auto s = texr_at(*bytes, static_cast<std::size_t>(sharer)).record;
        const auto o = texr_at(*bytes, static_cast<std::size_t>(owner)).record;
        CHECK(get_u32(*bytes, s + 36) == get_u32(*bytes, o + 36));
        CHECK(get_u32(*bytes, s + 40) == get_u32(*bytes, o + 40));
    }
    // TEXD holds textures 0, 1 and 3 back to back and ends with 3's data: nothing for 2 and 4.
    const auto t1 = texr_at(*bytes, 1), t3 = texr_at(*bytes, 3);
    CHECK(get_u32(*bytes, t3.record + 36) ==
          fmt::align16(get_u32(*bytes, t1.record + 36) + get_u32(*bytes, t1.record + 40)));
    CHECK(get_u32(*bytes, t3.record + 36) + get_u32(*bytes, t3.record + 40) == t3.texd_size);

    auto back = vmesh::read(*bytes);
    REQUIRE(back);
    CHECK(back->minor_version == vmesh::kMinorShared);
    REQUIRE(back->textures.size() == 5);
    const std::vector<std::int32_t> shares{-1, -1, 0, -1, 3};
    for (std::size_t i = 0; i < 5; ++i) {
        INFO("texture " << i);
        CHECK(back->textures[i].shares_data_of == shares[i]);
        const std::size_t source = shares[i] < 0 ? i : static_cast<std::size_t>(shares[i]);
        CHECK(back->textures[i].mips == back->textures[source].mips);
        CHECK(back->textures[i].stored == back->textures[source].stored);
        CHECK(back->textures[i].sampler.wrap_s == mesh.textures[i].sampler.wrap_s);
        CHECK(back->textures[i].sampler.mag_filter == mesh.textures[i].sampler.mag_filter);
    }
    auto again = vmesh::write(*back);
    REQUIRE(again);
    CHECK(*again == *bytes);
}

TEST_CASE("shared texture data: a damaged sharing record names its texture and field", "[textures]") {
    const auto bytes = *vmesh::write(samples::shared_texture_sample_mesh());
    const auto at2 = texr_at(bytes, 2).record;
    const std::uint32_t offset0 = get_u32(bytes, texr_at(bytes, 0).record + 36);
    const std::uint32_t offset1 = get_u32(bytes, texr_at(bytes, 1).record + 36);

    // An offset that is neither the next data nor an earlier texture's.
    auto r = read_with(bytes, 2, 36, offset0 + 16);
    REQUIRE_FALSE(r);
    CHECK(r.error().code == fmt::ErrorCode::BadLayout);
    CHECK(r.error().offset == at2 + 36);
    CHECK_THAT(r.error().message, Catch::Contains("texture 2") && Catch::Contains("earlier texture"));
    // Another earlier texture's range, whose data it does not match (a PNG normal map of 4 x 4).
    r = read_with(bytes, 2, 36, offset1);
    REQUIRE_FALSE(r);
    CHECK(r.error().code == fmt::ErrorCode::BadLayout);
    CHECK(r.error().offset == at2 + 40);
    CHECK_THAT(r.error().message, Catch::Contains("texture 2 shares texture 1's data"));
    // The owner's range with another size, mip count, encoding, content or stored level count.
    for (auto [field, value, code] :
         {std::tuple{0u, 4u, fmt::ErrorCode::BadValue}, std::tuple{8u, 2u, fmt::ErrorCode::BadValue},
          std::tuple{12u, 2u, fmt::ErrorCode::BadValue}, std::tuple{16u, 0u, fmt::ErrorCode::BadValue},
          std::tuple{44u, 2u, fmt::ErrorCode::BadValue}, std::tuple{40u, 8u, fmt::ErrorCode::BadLayout}}) {
        INFO("field " << field);
        r = read_with(bytes, 2, field, value);
        REQUIRE_FALSE(r);
        CHECK(r.error().code == code);
        CHECK(r.error().offset == at2 + field);
        CHECK_THAT(r.error().message, Catch::Contains("texture 2 shares texture 0's data"));
    }
    // Record 4 (rgba8) pointed at texture 0's range (texture 2's too, but a sharer is never an
    // owner): the first owner of that offset is 0, whose data size differs.
    r = read_with(bytes, 4, 36, offset0);
    REQUIRE_FALSE(r);
    CHECK(r.error().code == fmt::ErrorCode::BadLayout);
    CHECK(r.error().offset == texr_at(bytes, 4).record + 40);
    CHECK_THAT(r.error().message, Catch::Contains("texture 4 shares texture 0's data"));
}

TEST_CASE("shared texture data: a 1.1 file cannot share", "[textures]") {
    auto bytes = *vmesh::write(samples::shared_texture_sample_mesh());
    bytes[6] = static_cast<std::uint8_t>(vmesh::kMinorBase);
    samples::repair_checksums(bytes);
    auto r = vmesh::read(bytes);
    REQUIRE_FALSE(r);
    CHECK(r.error().code == fmt::ErrorCode::BadLayout);
    CHECK(r.error().offset == texr_at(bytes, 2).record + 36);
}

namespace {

// The file offset of submesh record `i` (SUBM) and of VENC record `i`.
std::pair<std::uint64_t, std::uint64_t> subm_venc_at(const std::vector<std::uint8_t>& bytes, std::size_t i) {
    auto parsed = fmt::parse_container(bytes, vmesh::kMagic, vmesh::kVersion.major);
    REQUIRE(parsed);
    return {parsed->find(fmt::fourcc("SUBM"))->offset + 128 * i, parsed->find(fmt::fourcc("VENC"))->offset + 128 * i};
}

}  // namespace

TEST_CASE("shared geometry: equal codes under another position offset are stored once (1.2)", "[geometry]") {
    const vmesh::Mesh mesh = samples::shared_geometry_sample_mesh();
    auto bytes = vmesh::write(mesh);
    REQUIRE(bytes);
    CHECK((*bytes)[6] == vmesh::kMinorShared);
    auto plain = vmesh::write(samples::compact_sample_mesh(true));
    REQUIRE(plain);
    CHECK((*plain)[6] == vmesh::kMinorBase);
    const auto [subm2, venc2] = subm_venc_at(*bytes, 2);
    CHECK(get_u32(*bytes, subm2 + 88) == 2);  // submesh 1's, plus one
    const auto [subm1, venc1] = subm_venc_at(*bytes, 1);
    for (std::uint64_t k = 0; k < 6; ++k)
        CHECK(get_u32(*bytes, subm2 + 64 + 4 * k) == get_u32(*bytes, subm1 + 64 + 4 * k));
    CHECK(get_u32(*bytes, subm2 + 24) == get_u32(*bytes, subm1 + 24));
    // Brute force: the file is the 1.1 file of the model without the copy plus two records.
    vmesh::Mesh without = mesh;
    without.submeshes.erase(without.submeshes.begin() + 2);
    without.nodes[0].submesh_count = 2;
    without.nodes[1].first_submesh = 2;
    auto smaller = vmesh::write(without);
    REQUIRE(smaller);
    CHECK(bytes->size() == smaller->size() + 2 * 128);

    auto back = vmesh::read(*bytes);
    REQUIRE(back);
    CHECK(back->submeshes[2].geometry_source == 1);
    CHECK(back->submeshes[1].geometry_source == -1);
    // Decoded with its own offset: the copy's positions are the source's moved by +8 in x.
    const auto& p1 = back->submeshes[1].attributes[static_cast<std::size_t>(vmesh::Attribute::Position)];
    const auto& p2 = back->submeshes[2].attributes[static_cast<std::size_t>(vmesh::Attribute::Position)];
    REQUIRE(p1.size() == p2.size());
    for (std::size_t i = 0; i < p1.size(); ++i) CHECK(p2[i] == Approx(i % 3 == 0 ? p1[i] + 8 : p1[i]).margin(1e-5));
    auto again = vmesh::write(*back);
    REQUIRE(again);
    CHECK(*again == *bytes);
}

TEST_CASE("shared geometry: a damaged sharing submesh names its submesh and field", "[geometry]") {
    const auto bytes = *vmesh::write(samples::shared_geometry_sample_mesh());
    const auto [subm2, venc2] = subm_venc_at(bytes, 2);
    auto with = [&](std::uint64_t at, std::uint32_t v) {
        auto b = bytes;
        set_u32(b, at, v);
        samples::repair_checksums(b);
        return vmesh::read(b);
    };
    for (std::uint32_t source : {3u, 4u, 100u}) {  // itself, a later one, none
        auto r = with(subm2 + 88, source);
        REQUIRE_FALSE(r);
        CHECK(r.error().code == fmt::ErrorCode::BadValue);
        CHECK(r.error().offset == subm2 + 88);
    }
    // Submesh 0's geometry (another stream set): its VENC record differs beyond the offset.
    auto r = with(subm2 + 88, 1);
    REQUIRE_FALSE(r);
    CHECK(r.error().code == fmt::ErrorCode::BadValue);
    CHECK(r.error().offset >= venc2);
    CHECK(r.error().offset < venc2 + 128);
    CHECK_THAT(r.error().message, Catch::Contains("shares submesh 0's geometry"));
    // Another scale in the sharing record; another vertex count.
    r = with(venc2 + 68, 0x40000000);
    REQUIRE_FALSE(r);
    CHECK(r.error().offset == venc2 + 68);
    r = with(subm2 + 12, 5);
    REQUIRE_FALSE(r);
    CHECK(r.error().code == fmt::ErrorCode::BadValue);
    CHECK(r.error().offset == subm2 + 12);
    // A 1.1 file has no geometry source.
    auto old = bytes;
    old[6] = static_cast<std::uint8_t>(vmesh::kMinorBase);
    samples::repair_checksums(old);
    r = vmesh::read(old);
    REQUIRE_FALSE(r);
    CHECK(r.error().offset == subm2 + 88);
}

namespace {

// The decoded bytes a model holds, each buffer counted once however many records hold it (what
// fmt::SharedVector shares), and the bytes it would hold with a copy per record (`naive`).
struct HeldBytes {
    std::uint64_t distinct = 0, naive = 0;
};
HeldBytes held_bytes(const vmesh::Mesh& m) {
    HeldBytes held;
    std::set<const void*> seen;
    const auto count = [&](const void* buffer, std::uint64_t bytes) {
        held.naive += bytes;
        if (buffer != nullptr && seen.insert(buffer).second) held.distinct += bytes;
    };
    const auto levels = [](const fmt::SharedVector<std::vector<std::uint8_t>>& v) {
        std::uint64_t n = 0;
        for (const auto& level : v) n += level.size();
        return n;
    };
    for (const vmesh::Texture& t : m.textures) {
        count(t.mips.data(), levels(t.mips));
        count(t.stored.data(), levels(t.stored));
    }
    for (const vmesh::Submesh& s : m.submeshes) {
        for (const auto& stream : s.attributes) count(stream.data(), stream.size() * sizeof(float));
        for (const auto& packed : s.geometry.packed) count(packed.data(), packed.size());
        count(s.indices.data(), s.indices.size() * sizeof(std::uint32_t));
    }
    return held;
}

// shared_geometry_sample_mesh() plus `copies` copies of submesh 1 at its own place and `moved`
// copies moved by +8 k in x (all in node 0), and `textures` copies of texture 0 with other
// samplers: a file of many sharing records over the same distinct data.
vmesh::Mesh many_sharing_records(std::size_t copies, std::size_t moved, std::size_t textures) {
    vmesh::Mesh m = samples::shared_geometry_sample_mesh();
    std::vector<vmesh::Submesh> extra;
    for (std::size_t k = 0; k < copies + moved; ++k) {
        vmesh::Submesh s = m.submeshes[1];
        if (k >= copies) s.geometry.position_offset[0] += 8.0f * static_cast<float>(k - copies + 1);
        extra.push_back(std::move(s));
    }
    m.submeshes.insert(m.submeshes.begin() + 3, extra.begin(), extra.end());
    m.nodes[0].submesh_count += static_cast<std::uint32_t>(extra.size());
    m.nodes[0].aabb_max[0] += 8.0f * static_cast<float>(moved);
    m.nodes[1].first_submesh += static_cast<std::uint32_t>(extra.size());
    for (std::size_t k = 0; k < textures; ++k) {
        vmesh::Texture t = m.textures[0];
        t.sampler.wrap_s = k % 2 ? 0x812F : 0x8370;
        t.sampler.mag_filter = k % 3 ? 0x2600 : 0x2601;
        m.textures.push_back(std::move(t));
    }
    return m;
}

}  // namespace

TEST_CASE("sharing records: decoded memory follows the distinct data, not the records", "[geometry][textures]") {
    auto base = vmesh::read(*vmesh::write(many_sharing_records(0, 0, 0)));
    REQUIRE(base);
    const HeldBytes alone = held_bytes(*base);
    const std::size_t copies = 2500, moved = 2500, textures = 2000;
    const auto bytes = vmesh::write(many_sharing_records(copies, moved, textures));
    REQUIRE(bytes);
    auto back = vmesh::read(*bytes);
    REQUIRE(back);
    REQUIRE(back->submeshes.size() == base->submeshes.size() + copies + moved);
    const HeldBytes held = held_bytes(*back);
    // Only the moved copies' positions are decoded again (their own position offset): 12 bytes a
    // vertex each. Everything else is the distinct data of the file without the copies.
    const std::uint64_t vertices = back->submeshes[1].vertex_count;
    CHECK(held.distinct == alone.distinct + moved * vertices * 3 * sizeof(float));
    CHECK(held.naive > 10 * held.distinct);  // what a copy per record would hold (11.8 times here)
    // Every copy shares submesh 1's buffers; the texture copies texture 0's levels.
    for (std::size_t i = 3; i < 3 + copies + moved; ++i) {
        const vmesh::Submesh& s = back->submeshes[i];
        CHECK(s.geometry_source == 1);
        CHECK(s.indices.shares_buffer_with(back->submeshes[1].indices));
        constexpr auto kNormal = static_cast<std::size_t>(vmesh::Attribute::Normal);
        CHECK(s.attributes[kNormal].shares_buffer_with(back->submeshes[1].attributes[kNormal]));
    }
    for (std::size_t t = 2; t < back->textures.size(); ++t) {
        CHECK(back->textures[t].shares_data_of == 0);
        CHECK(back->textures[t].mips.shares_buffer_with(back->textures[0].mips));
    }
    // The moved copies decode to the source's positions moved by their offset.
    const auto& p1 = back->submeshes[1].attributes[0];
    const auto& last = back->submeshes[2 + copies + moved].attributes[0];
    REQUIRE(last.size() == p1.size());
    for (std::size_t k = 0; k < p1.size(); ++k)
        CHECK(last[k] == Approx(k % 3 == 0 ? p1[k] + 8.0f * static_cast<float>(moved) : p1[k]).margin(1e-2));
    // A change to one copy stays in that copy.
    vmesh::Mesh changed = *back;
    changed.submeshes[3].indices[0] = 1 - changed.submeshes[3].indices[0];
    CHECK(changed.submeshes[1].indices[0] == back->submeshes[1].indices[0]);
    CHECK(back->submeshes[3].indices == back->submeshes[1].indices);
    // And the model writes the same bytes again.
    auto again = vmesh::write(*back);
    REQUIRE(again);
    CHECK(*again == *bytes);
}

TEST_CASE("shared texture data: 5,000 textures share as the brute-force rule says", "[textures][scale]") {
    // Copies of the sample's two textures with other samplers, some with one texel changed: each
    // shares the first earlier owner with equal data (compared here with every earlier owner).
    vmesh::Mesh m = samples::sample_mesh();
    std::uint64_t state = 7;
    const auto next = [&state](std::uint64_t n) {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return (state >> 33) % n;
    };
    const std::size_t originals = m.textures.size();
    for (std::size_t k = 0; m.textures.size() < 5000; ++k) {
        vmesh::Texture t = m.textures[next(originals)];
        t.sampler.wrap_t = next(2) ? 0x812F : 0x2901;
        if (next(4) == 0) t.mips[0][next(t.mips[0].size())] ^= static_cast<std::uint8_t>(1 + next(3));
        m.textures.push_back(std::move(t));
    }
    std::vector<std::int32_t> expected(m.textures.size(), -1);
    std::vector<std::size_t> owners;
    for (std::size_t i = 0; i < m.textures.size(); ++i) {
        const vmesh::Texture& t = m.textures[i];
        for (std::size_t j : owners) {
            const vmesh::Texture& o = m.textures[j];
            if (o.width == t.width && o.height == t.height && o.srgb == t.srgb && o.mips == t.mips) {
                expected[i] = static_cast<std::int32_t>(j);
                break;
            }
        }
        if (expected[i] < 0) owners.push_back(i);
    }
    CHECK(owners.size() > originals);  // some changed texels made new owners
    CHECK(vmesh::shared_texture_data(m) == expected);
}
