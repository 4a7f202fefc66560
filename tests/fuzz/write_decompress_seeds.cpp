// write_decompress_seeds DIR: one valid fuzz_decompress input per route (meshoptimizer's and
// Draco's own encoders over a small wavy grid), so mutations start from real streams.
#include <meshoptimizer.h>

#include <draco/compression/encode.h>
#include <draco/mesh/triangle_soup_mesh_builder.h>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace {

void write(const std::string& dir, int route, std::uint32_t count, const std::vector<unsigned char>& stream) {
    std::ofstream f(dir + "/route" + std::to_string(route) + ".bin", std::ios::binary);
    const unsigned char head[3] = {static_cast<unsigned char>(route), static_cast<unsigned char>(count & 0xff),
                                   static_cast<unsigned char>(count >> 8)};
    f.write(reinterpret_cast<const char*>(head), 3);
    f.write(reinterpret_cast<const char*>(stream.data()), static_cast<std::streamsize>(stream.size()));
}

std::vector<unsigned char> vertices(const void* data, std::size_t count, std::size_t stride) {
    std::vector<unsigned char> out(meshopt_encodeVertexBufferBound(count, stride));
    out.resize(meshopt_encodeVertexBuffer(out.data(), out.size(), data, count, stride));
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: write_decompress_seeds DIR\n");
        return 2;
    }
    const std::string dir = argv[1];
    const int n = 6, count = n * n;
    std::vector<float> pos, nrm4, quat, uv;
    std::vector<unsigned int> idx;
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const float z = 0.2f * std::sin(float(x)) * std::cos(float(y));
            pos.insert(pos.end(), {float(x), float(y), z});
            const float l = std::sqrt(1 + z * z);
            nrm4.insert(nrm4.end(), {z / l, 0, 1 / l, 0});
            quat.insert(quat.end(), {0, std::sin(0.1f * float(x)), 0, std::cos(0.1f * float(x))});
            uv.insert(uv.end(), {float(x) / n, float(y) * 3.5f});
        }
    for (int y = 0; y + 1 < n; ++y)
        for (int x = 0; x + 1 < n; ++x) {
            const unsigned a = unsigned(y * n + x);
            idx.insert(idx.end(), {a, a + 1, a + n + 1, a, a + n + 1, a + n});
        }
    write(dir, 0, count, vertices(pos.data(), count, 12));
    std::vector<signed char> oct(count * 4);
    meshopt_encodeFilterOct(oct.data(), count, 4, 8, nrm4.data());
    write(dir, 1, count, vertices(oct.data(), count, 4));
    std::vector<short> q(count * 4);
    meshopt_encodeFilterQuat(q.data(), count, 8, 12, quat.data());
    write(dir, 2, count, vertices(q.data(), count, 8));
    std::vector<unsigned int> e(count * 2);
    meshopt_encodeFilterExp(e.data(), count, 8, 15, uv.data());
    write(dir, 3, count, vertices(e.data(), count, 8));
    std::vector<unsigned char> ib(meshopt_encodeIndexBufferBound(idx.size(), count));
    ib.resize(meshopt_encodeIndexBuffer(ib.data(), ib.size(), idx.data(), idx.size()));
    write(dir, 4, std::uint32_t(idx.size()), ib);
    std::vector<unsigned char> is(meshopt_encodeIndexSequenceBound(idx.size(), count));
    is.resize(meshopt_encodeIndexSequence(is.data(), is.size(), idx.data(), idx.size()));
    write(dir, 5, std::uint32_t(idx.size()), is);

    draco::TriangleSoupMeshBuilder b;
    const int faces = int(idx.size() / 3);
    b.Start(faces);
    const int pa = b.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
    const int na = b.AddAttribute(draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32);
    std::vector<float> nrm3;
    for (int v = 0; v < count; ++v) nrm3.insert(nrm3.end(), {nrm4[v * 4u], nrm4[v * 4u + 1], nrm4[v * 4u + 2]});
    for (int f = 0; f < faces; ++f) {
        const unsigned* t = &idx[f * 3u];
        b.SetAttributeValuesForFace(pa, draco::FaceIndex(f), &pos[t[0] * 3], &pos[t[1] * 3], &pos[t[2] * 3]);
        b.SetAttributeValuesForFace(na, draco::FaceIndex(f), &nrm3[t[0] * 3], &nrm3[t[1] * 3], &nrm3[t[2] * 3]);
    }
    auto mesh = b.Finalize();
    draco::Encoder enc;
    enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, 11);
    draco::EncoderBuffer out;
    if (!enc.EncodeMeshToBuffer(*mesh, &out).ok()) return 1;
    write(dir, 6, mesh->num_points(), std::vector<unsigned char>(out.data(), out.data() + out.size()));
    return 0;
}
