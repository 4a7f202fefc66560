// Untrusted glTF, part 1: where an asset's URIs may point, and the only file reads tinygltf makes.
//
// A buffer or image URI is decoded the way tinygltf decodes it (%XX escapes, '+' as a space) and
// accepted when it is
//   - a data: URI that tinygltf decodes (base64 of application/octet-stream, application/gltf-buffer,
//     image/png, image/jpeg, ...) of at most Options::max_data_uri characters, or
//   - a relative reference whose file lies inside the asset's directory or one of
//     Options::allowed_roots, both lexically (after removing "." and "..") and with every symlink
//     resolved, and which is a regular file when it exists (a FIFO or a device could hang the
//     read or never end).
// Refused, each an error at the URI's JSON pointer (/buffers/i/uri, /images/i/uri):
//   UriScheme       a scheme other than data: (http:, file:, ...), or a data: URI tinygltf cannot decode
//   UriAbsolute     an absolute path ("/etc/passwd", "//host/share")
//   UriEscapesRoot  a path that leaves the allowed roots through ".." or through a symlink
//   UriNotAFile     a directory, FIFO, socket or device
//   UriInvalid      a NUL byte (an escaped %00 would cut the path short when opened)
//   DataUriTooLong  a data: URI longer than Options::max_data_uri
// A missing file is not refused here: the loader reports it (GltfParseError for a buffer, IoError
// for an image).
#pragma once

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "verve/gl_asset_gen/expected.h"
#include "verve/gl_asset_gen/options.h"

namespace verve::gl_asset_gen {

// tinygltf's URI decoding (its dlib::urldecode): %XX to the byte, '+' to a space, else as is.
std::string decode_uri_like_tinygltf(const std::string& uri);

struct ResolvedUri {
    bool data = false;  // a data: URI (nothing to open)
    // For a file: the path exactly as tinygltf will open it (its JoinPath(base_dir, decoded URI)).
    std::string open_path;
    std::uint64_t file_bytes = 0;  // the file's size when it exists (0 otherwise)
};

// Checks one URI of document `file` (diagnostics name `file` and `pointer`) whose relative
// references resolve against `base_dir`; the codes are those of the file comment.
Expected<ResolvedUri> resolve_uri(const std::string& uri, const std::filesystem::path& base_dir, const Options& options,
                                  const std::string& file, const std::string& pointer);

// The file-system callbacks handed to tinygltf: they open only the paths `allow` was told about
// (so tinygltf's fallback of trying each URI against the working directory too finds nothing),
// check again at read time that each still resolves inside the roots and is a regular file (a
// symlink swapped in between is caught), read at most `max_bytes` per file, never expand `~` or
// shell words, never write, and record every file read in order.
class SandboxedFiles {
  public:
    SandboxedFiles(const std::filesystem::path& base_dir, const Options& options, std::uint64_t max_bytes);
    SandboxedFiles(const SandboxedFiles&) = delete;
    SandboxedFiles& operator=(const SandboxedFiles&) = delete;

    void allow(const std::string& open_path) { allowed_.insert(open_path); }
    const std::set<std::string>& allowed() const { return allowed_; }
    tinygltf::FsCallbacks callbacks();
    // Every file tinygltf read, lexically normalised, in read order (each once).
    const std::vector<std::string>& files_read() const { return read_; }

  private:
    static bool exists(const std::string& path, void* self);
    static std::string expand(const std::string& path, void* self);
    static bool read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* self);
    static bool write(std::string* err, const std::string& path, const std::vector<unsigned char>& bytes, void* self);
    bool still_inside(const std::string& path, std::string& why) const;

    std::vector<std::filesystem::path> canonical_roots_;
    std::set<std::string> allowed_;
    std::vector<std::string> read_;
    std::uint64_t max_bytes_;
};

}  // namespace verve::gl_asset_gen
