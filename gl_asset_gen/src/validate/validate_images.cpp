// An image's dimensions, read from its header without decoding the pixels (PNG IHDR, the JPEG
// frame header, WebP's VP8 / VP8L / VP8X chunk, the KTX2 header), as glTF-Validator reads them
// (ISSUES.md: IMAGE_NPOT_DIMENSIONS, an Info; IMAGE_DATA_INVALID for a JPEG whose marker segments
// cannot be walked; fixtures image/npot.gltf and image/invalid_image_data.gltf).
#include "validate_internal.h"

namespace verve::gl_asset_gen::validation {
namespace {

std::uint32_t be16(const std::uint8_t* p) {
    return static_cast<std::uint32_t>(p[0]) << 8 | p[1];
}
std::uint32_t be32(const std::uint8_t* p) {
    return be16(p) << 16 | be16(p + 2);
}
std::uint32_t le16(const std::uint8_t* p) {
    return static_cast<std::uint32_t>(p[1]) << 8 | p[0];
}
std::uint32_t le24(const std::uint8_t* p) {
    return static_cast<std::uint32_t>(p[2]) << 16 | le16(p);
}
std::uint32_t le32(const std::uint8_t* p) {
    return static_cast<std::uint32_t>(p[3]) << 24 | le24(p);
}

struct Size {
    std::uint32_t width = 0, height = 0;
};

// The JPEG frame header's size: the marker segments walked from SOI to the first SOFn
// (ITU-T T.81 B.1.1); an error text when a segment length is impossible.
std::optional<Size> jpeg_size(const std::vector<std::uint8_t>& b, std::string& error) {
    std::size_t i = 2;
    while (i + 4 <= b.size()) {
        if (b[i] != 0xFF) {
            error = "Invalid JPEG marker.";
            return std::nullopt;
        }
        while (i + 1 < b.size() && b[i + 1] == 0xFF) ++i;  // fill bytes
        if (i + 4 > b.size()) break;
        const std::uint8_t marker = b[i + 1];
        if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length
            i += 2;
            continue;
        }
        if (marker == 0xD9 || marker == 0xDA) return std::nullopt;  // EOI / SOS before any frame header
        const std::uint32_t length = be16(&b[i + 2]);
        if (length < 2) {
            error = "Invalid JPEG marker segment length.";
            return std::nullopt;
        }
        const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
        if (sof) {
            if (length < 8 || i + 9 > b.size()) return std::nullopt;
            return Size{be16(&b[i + 7]), be16(&b[i + 5])};
        }
        i += 2 + length;
    }
    return std::nullopt;  // truncated: not this check's to report
}

std::optional<Size> webp_size(const std::vector<std::uint8_t>& b) {
    if (b.size() < 30) return std::nullopt;
    const std::string chunk(reinterpret_cast<const char*>(&b[12]), 4);
    if (chunk == "VP8 " && b[23] == 0x9D && b[24] == 0x01 && b[25] == 0x2A)
        return Size{le16(&b[26]) & 0x3FFF, le16(&b[28]) & 0x3FFF};
    if (chunk == "VP8L" && b[20] == 0x2F) {
        const std::uint32_t bits = le32(&b[21]);
        return Size{(bits & 0x3FFF) + 1, ((bits >> 14) & 0x3FFF) + 1};
    }
    if (chunk == "VP8X") return Size{le24(&b[24]) + 1, le24(&b[27]) + 1};
    return std::nullopt;
}

bool power_of_two(std::uint32_t x) {
    return x != 0 && (x & (x - 1)) == 0;
}

}  // namespace

void check_image_data(const ImageFacts& im, const std::string& format, Issues& issues) {
    const std::string p = "/images/" + std::to_string(im.index);
    const auto& b = im.bytes;
    std::optional<Size> size;
    if (format == "image/png" && b.size() >= 24) {
        size = Size{be32(&b[16]), be32(&b[20])};
    } else if (format == "image/jpeg") {
        std::string error;
        size = jpeg_size(b, error);
        if (!error.empty()) issues.add("IMAGE_DATA_INVALID", p, "Image data is invalid. " + error);
    } else if (format == "image/webp") {
        size = webp_size(b);
    } else if (format == "image/ktx2" && b.size() >= 28) {
        size = Size{le32(&b[20]), le32(&b[24])};
    }
    if (size && size->width != 0 && size->height != 0 && (!power_of_two(size->width) || !power_of_two(size->height))) {
        issues.add("IMAGE_NPOT_DIMENSIONS", p,
                   "Image has non-power-of-two dimensions: " + std::to_string(size->width) + "x" +
                       std::to_string(size->height) + ".");
    }
}

}  // namespace verve::gl_asset_gen::validation
