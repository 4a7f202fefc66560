// OpenEXR reading without OpenImageIO (see exr.h for what is accepted and why).
#include "verve/gen_demo_hdr/exr.h"

#include <Iex.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfTiledInputFile.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "exr_layout.h"
#include "verve/formats/file_io.h"

namespace verve::ibl {
namespace {

bool has_exr_magic(std::span<const std::uint8_t> b) {
    return b.size() >= 4 && b[0] == 0x76 && b[1] == 0x2f && b[2] == 0x31 && b[3] == 0x01;
}

// A regular file mapped read-only while its layout is checked (exr_layout.h reads headers, tables
// and chunk headers: a few pages); unmapped before decoding, so the mapping never adds the file's
// size to the process's resident memory (an 8k float EXR is 400 MB). Empty when it cannot be mapped.
class MappedFile {
  public:
    MappedFile(int fd, std::size_t size) {
        void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
        if (p != MAP_FAILED) data_ = p, size_ = size;
    }
    ~MappedFile() {
        if (data_) ::munmap(data_, size_);
    }
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;
    bool ok() const { return data_ != nullptr; }
    std::span<const std::uint8_t> bytes() const { return {static_cast<const std::uint8_t*>(data_), size_}; }

  private:
    void* data_ = nullptr;
    std::size_t size_ = 0;
};

// The file's bytes as OpenEXR's input stream; memory-mapped, so chunks are decoded in place.
class MemoryStream final : public Imf::IStream {
  public:
    MemoryStream(std::span<const std::uint8_t> bytes, const std::string& name)
        : Imf::IStream(name.c_str()), bytes_(bytes) {}
    bool isMemoryMapped() const override { return true; }
    bool read(char c[], int n) override {
        std::memcpy(c, take(n), std::size_t(n));
        return pos_ < bytes_.size();
    }
    char* readMemoryMapped(int n) override { return const_cast<char*>(take(n)); }  // OpenEXR only reads it
    std::uint64_t tellg() override { return pos_; }
    void seekg(std::uint64_t pos) override { pos_ = pos; }

  private:
    const char* take(int n) {
        if (n < 0 || pos_ > bytes_.size() || std::uint64_t(n) > bytes_.size() - pos_)
            throw Iex::InputExc("Unexpected end of file.");
        const char* p = reinterpret_cast<const char*>(bytes_.data() + pos_);
        pos_ += std::uint64_t(n);
        return p;
    }
    std::span<const std::uint8_t> bytes_;
    std::uint64_t pos_ = 0;
};

// A file as OpenEXR's input stream, read with pread (no shared position, so every thread's stream
// shares one descriptor): OpenEXR copies each chunk into its own buffer, as when it opens a file.
class FileStream final : public Imf::IStream {
  public:
    FileStream(int fd, std::uint64_t size, const std::string& name)
        : Imf::IStream(name.c_str()), fd_(fd), size_(size) {}
    bool read(char c[], int n) override {
        if (n < 0 || pos_ > size_ || std::uint64_t(n) > size_ - pos_) throw Iex::InputExc("Unexpected end of file.");
        for (std::size_t done = 0; done < std::size_t(n);) {
            const ::ssize_t got = ::pread(fd_, c + done, std::size_t(n) - done, ::off_t(pos_ + done));
            if (got < 0 && errno == EINTR) continue;
            if (got <= 0) throw Iex::InputExc("Cannot read the file (changed while it was read?).");
            done += std::size_t(got);
        }
        pos_ += std::uint64_t(n);
        return pos_ < size_;
    }
    std::uint64_t tellg() override { return pos_; }
    void seekg(std::uint64_t pos) override { pos_ = pos; }

  private:
    int fd_;
    std::uint64_t size_;
    std::uint64_t pos_ = 0;
};

// Opens a fresh stream on the file for one reader.
using StreamSource = std::function<std::unique_ptr<Imf::IStream>()>;

// One OpenEXR reader of the file (part 0, level 0), on its own stream: each thread decodes its
// rows with its own, on the calling thread (no OpenEXR thread pool: see exr.h).
struct Reader {
    std::unique_ptr<Imf::IStream> stream;
    std::unique_ptr<Imf::InputFile> scanlines;
    std::unique_ptr<Imf::TiledInputFile> tiles;

    Reader(const StreamSource& open, bool tiled) : stream(open()) {
        if (tiled)
            tiles = std::make_unique<Imf::TiledInputFile>(*stream, 0);
        else
            scanlines = std::make_unique<Imf::InputFile>(*stream, 0);
    }
    const Imf::Header& header() const { return tiles ? tiles->header() : scanlines->header(); }
    void set_frame_buffer(const Imf::FrameBuffer& fb) {
        if (tiles)
            tiles->setFrameBuffer(fb);
        else
            scanlines->setFrameBuffer(fb);
    }
    // Blocks [b0, b1] of level 0: rows of chunks, or rows of tiles.
    void read_blocks(const ExrLayout& layout, std::int64_t b0, std::int64_t b1) {
        if (tiles) {
            tiles->readTiles(0, int(layout.level0_tiles_x) - 1, int(b0), int(b1), 0, 0);
        } else {
            const std::int64_t rows = layout.block_rows;
            scanlines->readPixels(int(layout.min_y + b0 * rows),
                                  int(std::min<std::int64_t>(layout.max_y, layout.min_y + (b1 + 1) * rows - 1)));
        }
    }
};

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

// The channels read as R, G, B (grey: one name); nullopt when declined (exr.h).
std::optional<std::array<const char*, 3>> rgb_channels(const Imf::ChannelList& channels) {
    std::array<const char*, 3> names{"R", "G", "B"};
    const bool rgb = channels.findChannel("R") && channels.findChannel("G") && channels.findChannel("B");
    std::size_t count = 0;
    for (auto it = channels.begin(); it != channels.end(); ++it) ++count;
    if (!rgb) {
        if (count != 1) return std::nullopt;
        names = {channels.begin().name(), nullptr, nullptr};  // grey: replicated after decoding
    }
    for (const char* n : names)
        if (n && !readable_channel(*channels.findChannel(n))) return std::nullopt;
    return names;
}

void set_metadata(const Imf::Header& header, LoadedImage& out) {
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
}

// Decodes every block of level 0 into `fb` on the caller's TBB arena. The error, if any, is that
// of the first block (in file order) OpenEXR cannot decode, whatever the thread count.
std::optional<Error> decode_blocks(const StreamSource& open, const ExrLayout& layout, const Imf::FrameBuffer& fb) {
    const std::int64_t h = std::int64_t(layout.max_y) - layout.min_y + 1;
    const std::int64_t blocks = (h + layout.block_rows - 1) / layout.block_rows;
    tbb::enumerable_thread_specific<std::unique_ptr<Reader>> readers;
    std::mutex failure_mutex;
    std::optional<std::pair<std::int64_t, std::string>> failure;
    auto read = [&](std::int64_t b0, std::int64_t b1) -> std::optional<std::string> {
        std::unique_ptr<Reader>& reader = readers.local();
        try {
            if (!reader) {
                reader = std::make_unique<Reader>(open, layout.tiled);
                reader->set_frame_buffer(fb);
            }
            reader->read_blocks(layout, b0, b1);
            return std::nullopt;
        } catch (const std::exception& e) {
            reader.reset();  // a fresh one for the next range: OpenEXR's state after a throw is its own
            return std::string(e.what());
        }
    };
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, blocks), [&](const tbb::blocked_range<std::int64_t>& r) {
        if (!read(r.begin(), r.end() - 1)) return;
        for (std::int64_t b = r.begin(); b < r.end(); ++b)  // which block: one at a time
            if (auto what = read(b, b)) {
                const std::lock_guard lock(failure_mutex);
                if (!failure || b < failure->first) failure = std::make_pair(b, *what);
                return;
            }
    });
    if (!failure) return std::nullopt;
    const std::size_t chunk = std::size_t(failure->first) * (layout.tiled ? layout.level0_tiles_x : 1);
    Error e{diag::ExitCode::InvalidInput, "BadExrData",
            std::string(layout.tiled ? "the tile row " : "the chunk ") + std::to_string(failure->first) +
                " does not decode (OpenEXR: " + failure->second + ")"};
    e.offset = layout.chunk_offsets[chunk];
    return e;
}

// Decodes a file whose layout passed check_exr_layout, each reader on a stream from `open`.
Result<std::optional<LoadedImage>> decode_checked(const ExrLayout& layout, const StreamSource& open) {
    if (layout.deep) return std::optional<LoadedImage>();
    LoadedImage out;
    Imf::FrameBuffer fb;
    std::array<const char*, 3> names{};
    try {
        const Reader first(open, layout.tiled);  // the header, as OpenEXR reads it
        const Imf::Header& header = first.header();
        const auto channels = rgb_channels(header.channels());
        if (!channels) return std::optional<LoadedImage>();
        names = *channels;
        const Imath::Box2i dw = header.dataWindow();
        // Not zero-filled (float_buffer.h): decode_blocks writes every texel of the data window (the
        // grey case its first channel, replicated below), or fails and the image is dropped.
        out.image =
            Image(std::uint32_t(dw.max.x - dw.min.x + 1), std::uint32_t(dw.max.y - dw.min.y + 1), kUninitialised);
        const std::size_t xs = 3 * sizeof(float), ys = xs * out.image.width;
        for (std::size_t c = 0; c < 3; ++c)
            if (names[c]) fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, &out.image.rgb[c], dw, xs, ys));
        set_metadata(header, out);
    } catch (const std::exception&) {
        return std::optional<LoadedImage>();  // what OpenEXR will not open: OpenImageIO decides (exr.h)
    }
    if (std::optional<Error> bad = decode_blocks(open, layout, fb)) return *bad;
    if (!names[1])
        for (std::size_t i = 0; i < out.image.rgb.size(); i += 3)
            out.image.rgb[i + 1] = out.image.rgb[i + 2] = out.image.rgb[i];
    return std::optional<LoadedImage>(std::move(out));
}

}  // namespace

Result<std::optional<LoadedImage>> decode_exr(std::span<const std::uint8_t> file, const std::string& name) {
    if (!has_exr_magic(file)) return std::optional<LoadedImage>();
    Result<ExrLayout> layout = check_exr_layout(file);
    if (!layout) return layout.error();
    return decode_checked(*layout, [&] { return std::make_unique<MemoryStream>(file, name); });
}

Result<std::optional<LoadedImage>> read_exr(const std::filesystem::path& path) {
    const std::string name = path.filename().string();
    struct Descriptor {
        int fd;
        ~Descriptor() {
            if (fd >= 0) ::close(fd);
        }
    } const file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
    const int fd = file.fd;
    if (fd < 0) return std::optional<LoadedImage>();  // OpenImageIO reports what cannot be opened
    std::array<std::uint8_t, 4> magic{};
    struct stat st {};
    if (::pread(fd, magic.data(), magic.size(), 0) != ::ssize_t(magic.size()) || !has_exr_magic(magic))
        return std::optional<LoadedImage>();
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) {
        const auto size = std::uint64_t(st.st_size);
        std::optional<Result<ExrLayout>> layout;
        if (const MappedFile mapped(fd, std::size_t(size)); mapped.ok()) layout = check_exr_layout(mapped.bytes());
        if (layout) {
            if (!*layout) return layout->error();
            return decode_checked(**layout, [&] { return std::make_unique<FileStream>(fd, size, name); });
        }
    }
    auto bytes = fmt::read_file(path);  // not a regular file, or not mappable: read whole
    if (!bytes) return std::optional<LoadedImage>();
    return decode_exr(*bytes, name);
}

}  // namespace verve::ibl
