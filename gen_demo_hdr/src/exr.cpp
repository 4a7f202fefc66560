// OpenEXR reading without OpenImageIO (see exr.h for what is accepted and why).
#include "verve/gen_demo_hdr/exr.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <tbb/task_arena.h>

#include <array>
#include <cstdint>
#include <exception>
#include <fstream>
#include <mutex>
#include <string>

namespace verve::ibl {
namespace {

constexpr std::uint64_t kMaxExrTexels = std::uint64_t(1) << 28;

bool has_exr_magic(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::array<char, 4> magic{};
    in.read(magic.data(), magic.size());
    return in && std::uint8_t(magic[0]) == 0x76 && std::uint8_t(magic[1]) == 0x2f && std::uint8_t(magic[2]) == 0x31 &&
           std::uint8_t(magic[3]) == 0x01;
}

// OpenImageIO's names for the compression attribute (its OpenEXR reader's table).
std::string compression_name(Imf::Compression c) {
    switch (c) {
        case Imf::NO_COMPRESSION: return "none";
        case Imf::RLE_COMPRESSION: return "rle";
        case Imf::ZIPS_COMPRESSION: return "zips";
        case Imf::ZIP_COMPRESSION: return "zip";
        case Imf::PIZ_COMPRESSION: return "piz";
        case Imf::PXR24_COMPRESSION: return "pxr24";
        case Imf::B44_COMPRESSION: return "b44";
        case Imf::B44A_COMPRESSION: return "b44a";
        case Imf::DWAA_COMPRESSION: return "dwaa";
        case Imf::DWAB_COMPRESSION: return "dwab";
        default: return "";
    }
}

bool readable_channel(const Imf::Channel& c) {
    return (c.type == Imf::HALF || c.type == Imf::FLOAT) && c.xSampling == 1 && c.ySampling == 1;
}

std::optional<LoadedImage> decode_exr(const std::filesystem::path& path) {
    // OpenEXR's pool, once: the threads TBB may use (the affinity mask, a task_arena's limit).
    static std::once_flag pool;
    std::call_once(pool, [] { Imf::setGlobalThreadCount(tbb::this_task_arena::max_concurrency()); });
    Imf::InputFile file(path.c_str(), Imf::globalThreadCount());
    const Imf::Header& header = file.header();
    const Imath::Box2i dw = header.dataWindow();
    const std::int64_t w = std::int64_t(dw.max.x) - dw.min.x + 1, h = std::int64_t(dw.max.y) - dw.min.y + 1;
    if (w <= 0 || h <= 0 || std::uint64_t(w) * std::uint64_t(h) > kMaxExrTexels) return std::nullopt;
    const Imf::ChannelList& channels = header.channels();
    std::array<const char*, 3> names{"R", "G", "B"};
    const bool rgb = channels.findChannel("R") && channels.findChannel("G") && channels.findChannel("B");
    std::size_t count = 0;
    for (auto it = channels.begin(); it != channels.end(); ++it) ++count;
    if (!rgb) {
        if (count != 1) return std::nullopt;
        names = {channels.begin().name(), nullptr, nullptr};  // grey: replicated below
    }
    for (const char* n : names)
        if (n && !readable_channel(*channels.findChannel(n))) return std::nullopt;
    // A header alone can claim 2^28 texels: allocate (and zero) them only for a file whose line
    // offset table is whole, so that a few hostile bytes do not cost gigabytes before readPixels
    // finds them truncated. An incomplete file goes to OpenImageIO like any other decline.
    if (!file.isComplete()) return std::nullopt;

    LoadedImage out;
    // Not zero-filled (float_buffer.h): readPixels writes every texel of the data window (the grey
    // case its first channel, replicated below), or throws and the image is dropped.
    out.image = Image(std::uint32_t(w), std::uint32_t(h), kUninitialised);
    const std::size_t xs = 3 * sizeof(float), ys = xs * std::size_t(w);
    Imf::FrameBuffer fb;
    for (std::size_t c = 0; c < 3; ++c)
        if (names[c]) fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, &out.image.rgb[c], dw, xs, ys));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    if (!rgb)
        for (std::size_t i = 0; i < out.image.rgb.size(); i += 3)
            out.image.rgb[i + 1] = out.image.rgb[i + 2] = out.image.rgb[i];
    out.format = "openexr";
    out.compression = compression_name(header.compression());
    if (Imf::hasChromaticities(header)) {
        const Imf::Chromaticities& ch = Imf::chromaticitiesAttribute(header).value();
        const Chromaticities c{ch.red.x,  ch.red.y,  ch.green.x, ch.green.y,
                               ch.blue.x, ch.blue.y, ch.white.x, ch.white.y};
        out.metadata_space = ColorSpace{"exr_chromaticities", c, false};
    } else {
        // OpenImageIO calls every other OpenEXR file linear (its "Linear": linear Rec.709 here)
        // unless the file names a space of its own.
        const auto* named = header.findTypedAttribute<Imf::StringAttribute>("oiio:ColorSpace");
        out.metadata_space = color_space_by_name(named ? named->value() : std::string("Linear"));
    }
    return out;
}

}  // namespace

std::optional<LoadedImage> read_exr(const std::filesystem::path& path) {
    if (!has_exr_magic(path)) return std::nullopt;
    try {
        return decode_exr(path);
    } catch (const std::exception&) {
        return std::nullopt;  // malformed, truncated, unsupported: OpenImageIO decides (exr.h)
    }
}

}  // namespace verve::ibl
