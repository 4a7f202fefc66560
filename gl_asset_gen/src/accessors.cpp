// Accessors: bounds-checked typed reads (see accessors.h for the rules).
#include "verve/gl_asset_gen/accessors.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

namespace verve::gl_asset_gen {
namespace {

std::string acc_ptr(int index) {
    return "/accessors/" + std::to_string(index);
}

// One component at `p` as T. Normalized integers follow glTF 2.0 section 3.11 exactly; the
// division is done in double so that, e.g., 32767 / 32767 is exactly 1.
template <class T>
T decode_component(const std::uint8_t* p, int component_type, bool normalized) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            std::int8_t v;
            std::memcpy(&v, p, 1);
            if (normalized) return static_cast<T>(std::max(static_cast<double>(v) / 127.0, -1.0));
            return static_cast<T>(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
            std::uint8_t v = *p;
            if (normalized) return static_cast<T>(static_cast<double>(v) / 255.0);
            return static_cast<T>(v);
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            std::int16_t v;
            std::memcpy(&v, p, 2);
            if (normalized) return static_cast<T>(std::max(static_cast<double>(v) / 32767.0, -1.0));
            return static_cast<T>(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t v;
            std::memcpy(&v, p, 2);
            if (normalized) return static_cast<T>(static_cast<double>(v) / 65535.0);
            return static_cast<T>(v);
        }
        case TINYGLTF_COMPONENT_TYPE_INT: {
            std::int32_t v;
            std::memcpy(&v, p, 4);
            if (normalized) return static_cast<T>(std::max(static_cast<double>(v) / 2147483647.0, -1.0));
            return static_cast<T>(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            std::uint32_t v;
            std::memcpy(&v, p, 4);
            if (normalized) return static_cast<T>(static_cast<double>(v) / 4294967295.0);
            return static_cast<T>(v);
        }
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float v;
            std::memcpy(&v, p, 4);
            return static_cast<T>(v);
        }
        case TINYGLTF_COMPONENT_TYPE_DOUBLE: {  // not glTF 2.0, but tinygltf knows it
            double v;
            std::memcpy(&v, p, 8);
            return static_cast<T>(v);
        }
        default: return T{};
    }
}

// Where the bytes of one strided element array live, after every check.
struct View {
    const std::uint8_t* base = nullptr;  // first element
    std::size_t stride = 0;
};

// Element layout of an accessor type: `columns` columns of `rows` components, each column
// starting at a 4-byte boundary (glTF 2.0 section 3.6.2.4, matrices of 1- and 2-byte components).
struct Layout {
    std::uint32_t rows = 0;
    std::uint32_t columns = 0;
    std::size_t column_stride = 0;
    std::size_t element_size = 0;
};

Layout layout_of(int type, std::uint32_t csize) {
    Layout l;
    switch (type) {
        case TINYGLTF_TYPE_MAT2:
            l.rows = 2;
            l.columns = 2;
            break;
        case TINYGLTF_TYPE_MAT3:
            l.rows = 3;
            l.columns = 3;
            break;
        case TINYGLTF_TYPE_MAT4:
            l.rows = 4;
            l.columns = 4;
            break;
        default:
            l.rows = type_components(type);
            l.columns = 1;
            break;
    }
    const std::size_t column_bytes = std::size_t{l.rows} * csize;
    l.column_stride = l.columns > 1 ? (column_bytes + 3) / 4 * 4 : column_bytes;
    l.element_size = l.column_stride * (l.columns - 1) + column_bytes;
    return l;
}

// Resolves buffer view `view_index` for `count` elements of `element_size` bytes at
// `byte_offset`, with `stride` (0: tightly packed). Every failure names `owner`.
Expected<View> resolve_view(const Document& doc, int view_index, std::size_t byte_offset, std::size_t count,
                            std::size_t element_size, bool allow_stride, const std::string& owner,
                            const std::string& view_pointer) {
    const auto& m = doc.model;
    if (view_index < 0 || static_cast<std::size_t>(view_index) >= m.bufferViews.size()) {
        return diag::error("UNRESOLVED_REFERENCE", doc.file, view_pointer,
                           "is " + std::to_string(view_index) + ", but the asset has " +
                               std::to_string(m.bufferViews.size()) + " buffer views");
    }
    const auto& bv = m.bufferViews[static_cast<std::size_t>(view_index)];
    const std::string bv_ptr = "/bufferViews/" + std::to_string(view_index);
    if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= m.buffers.size()) {
        return diag::error(
            "UNRESOLVED_REFERENCE", doc.file, bv_ptr + "/buffer",
            "is " + std::to_string(bv.buffer) + ", but the asset has " + std::to_string(m.buffers.size()) + " buffers");
    }
    const auto& buffer = m.buffers[static_cast<std::size_t>(bv.buffer)];
    if (bv.byteOffset > buffer.data.size() || bv.byteLength > buffer.data.size() - bv.byteOffset) {
        return diag::error("BUFFER_VIEW_TOO_LONG", doc.file, bv_ptr,
                           "byteOffset " + std::to_string(bv.byteOffset) + " + byteLength " +
                               std::to_string(bv.byteLength) + " exceeds the buffer's " +
                               std::to_string(buffer.data.size()) + " loaded bytes");
    }
    std::size_t stride = element_size;
    if (allow_stride && bv.byteStride != 0) {
        if (bv.byteStride < element_size || bv.byteStride > 252 || bv.byteStride % 4 != 0) {
            return diag::error("BadByteStride", doc.file, bv_ptr + "/byteStride",
                               "is " + std::to_string(bv.byteStride) + ", but the element of " + owner + " is " +
                                   std::to_string(element_size) +
                                   " bytes (a stride is a multiple of 4 in [element size, 252])");
        }
        stride = bv.byteStride;
    }
    if (count > 0) {
        // byte_offset + stride * (count - 1) + element_size <= byteLength, without overflow.
        const std::size_t len = bv.byteLength;
        const bool fits = byte_offset <= len && element_size <= len - byte_offset &&
                          (count - 1) <= (len - byte_offset - element_size) / std::max<std::size_t>(stride, 1);
        if (!fits) {
            return diag::error("ACCESSOR_TOO_LONG", doc.file, owner,
                               std::to_string(count) + " elements of " + std::to_string(element_size) +
                                   " bytes (stride " + std::to_string(stride) + ") at byteOffset " +
                                   std::to_string(byte_offset) + " do not fit in buffer view " +
                                   std::to_string(view_index) + " (" + std::to_string(len) + " bytes)");
        }
    }
    return View{buffer.data.data() + bv.byteOffset + byte_offset, stride};
}

template <class T>
void read_elements(const View& v, const Layout& l, int ctype, bool normalized, std::size_t count, T* out) {
    const std::uint32_t csize = component_size(ctype);
    const std::uint32_t comps = l.rows * l.columns;
    if constexpr (std::is_same_v<T, float>) {
        if (ctype == TINYGLTF_COMPONENT_TYPE_FLOAT && l.columns == 1) {
            const std::size_t bytes = std::size_t{comps} * 4;
            if (v.stride == bytes) {
                std::memcpy(out, v.base, bytes * count);
                return;
            }
            for (std::size_t i = 0; i < count; ++i) std::memcpy(out + i * comps, v.base + i * v.stride, bytes);
            return;
        }
    }
    if (l.columns == 1 && !normalized) {
        // Plain integers of one column (indices, quantised attributes): the component type is
        // resolved once instead of per component.
        auto plain = [&](auto tag) {
            using C = decltype(tag);
            for (std::size_t i = 0; i < count; ++i) {
                const std::uint8_t* e = v.base + i * v.stride;
                for (std::uint32_t r = 0; r < comps; ++r) {
                    C value;
                    std::memcpy(&value, e + r * sizeof(C), sizeof(C));
                    out[i * comps + r] = static_cast<T>(value);
                }
            }
        };
        switch (ctype) {
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: plain(std::uint8_t{}); return;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: plain(std::uint16_t{}); return;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: plain(std::uint32_t{}); return;
            case TINYGLTF_COMPONENT_TYPE_BYTE: plain(std::int8_t{}); return;
            case TINYGLTF_COMPONENT_TYPE_SHORT: plain(std::int16_t{}); return;
            default: break;
        }
    }
    for (std::size_t i = 0; i < count; ++i) {
        const std::uint8_t* e = v.base + i * v.stride;
        T* o = out + i * comps;
        for (std::uint32_t c = 0; c < l.columns; ++c) {
            for (std::uint32_t r = 0; r < l.rows; ++r) {
                *o++ = decode_component<T>(e + c * l.column_stride + r * csize, ctype, normalized);
            }
        }
    }
}

template <class T>
Expected<std::vector<T>> read_typed(const Document& doc, int index, const std::string& reference,
                                    std::uint32_t& components_out) {
    const auto& m = doc.model;
    if (index < 0 || static_cast<std::size_t>(index) >= m.accessors.size()) {
        return diag::error(
            "UNRESOLVED_REFERENCE", doc.file, reference,
            "is " + std::to_string(index) + ", but the asset has " + std::to_string(m.accessors.size()) + " accessors");
    }
    const auto& a = m.accessors[static_cast<std::size_t>(index)];
    const std::string ptr = acc_ptr(index);
    const std::uint32_t csize = component_size(a.componentType);
    if (csize == 0 || a.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE) {
        return diag::error("INVALID_COMPONENT_TYPE", doc.file, ptr + "/componentType",
                           "is " + std::to_string(a.componentType) + ", not a glTF 2.0 component type");
    }
    const std::uint32_t comps = type_components(a.type);
    if (comps == 0)
        return diag::error("INVALID_ACCESSOR_TYPE", doc.file, ptr + "/type", "is not a glTF 2.0 accessor type");
    if (a.count > std::numeric_limits<std::uint32_t>::max() / 16) {
        return diag::error("ACCESSOR_TOO_LONG", doc.file, ptr + "/count",
                           "is " + std::to_string(a.count) + ", too many elements");
    }
    const Layout layout = layout_of(a.type, csize);
    components_out = comps;
    std::vector<T> out;
    if (a.bufferView >= 0) {
        auto view =
            resolve_view(doc, a.bufferView, a.byteOffset, a.count, layout.element_size, true, ptr, ptr + "/bufferView");
        if (!view) return view.error();
        // Tightly packed values of the output type, suitably aligned: one copy, no zero-fill first.
        const bool same_type =
            (std::is_same_v<T, float> && a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) ||
            (std::is_same_v<T, std::uint32_t> && a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
        const bool packed = layout.columns == 1 && view->stride == layout.element_size;
        const bool aligned = reinterpret_cast<std::uintptr_t>(view->base) % alignof(T) == 0;
        if (same_type && packed && aligned && !a.normalized) {
            const T* first = reinterpret_cast<const T*>(view->base);
            out.assign(first, first + a.count * comps);
        } else {
            out.resize(a.count * comps);
            read_elements(*view, layout, a.componentType, a.normalized, a.count, out.data());
        }
    } else {
        out.assign(a.count * comps, T{});
    }
    if (a.sparse.isSparse) {
        const std::string sp = ptr + "/sparse";
        const auto scount = static_cast<std::size_t>(std::max(a.sparse.count, 0));
        if (a.sparse.count < 1 || scount > a.count) {
            return diag::error(
                "ACCESSOR_SPARSE_COUNT_OUT_OF_RANGE", doc.file, sp + "/count",
                "is " + std::to_string(a.sparse.count) + ", outside [1, " + std::to_string(a.count) + "]");
        }
        const int ict = a.sparse.indices.componentType;
        if (ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
            return diag::error("INVALID_COMPONENT_TYPE", doc.file, sp + "/indices/componentType",
                               "is " + std::to_string(ict) + ", but sparse indices are unsigned byte, short or int");
        }
        const Layout ilayout = layout_of(TINYGLTF_TYPE_SCALAR, component_size(ict));
        auto iview = resolve_view(doc, a.sparse.indices.bufferView,
                                  static_cast<std::size_t>(std::max(a.sparse.indices.byteOffset, 0)), scount,
                                  ilayout.element_size, false, sp + "/indices", sp + "/indices/bufferView");
        if (!iview) return iview.error();
        auto vview = resolve_view(doc, a.sparse.values.bufferView,
                                  static_cast<std::size_t>(std::max(a.sparse.values.byteOffset, 0)), scount,
                                  layout.element_size, false, sp + "/values", sp + "/values/bufferView");
        if (!vview) return vview.error();
        std::vector<std::uint32_t> sidx(scount);
        read_elements(*iview, ilayout, ict, false, scount, sidx.data());
        std::vector<T> svals(scount * comps);
        read_elements(*vview, layout, a.componentType, a.normalized, scount, svals.data());
        for (std::size_t k = 0; k < scount; ++k) {
            if (sidx[k] >= a.count) {
                return diag::error("ACCESSOR_SPARSE_INDEX_OOB", doc.file, sp + "/indices",
                                   "sparse index " + std::to_string(k) + " is " + std::to_string(sidx[k]) +
                                       ", but the accessor has " + std::to_string(a.count) + " elements");
            }
            std::copy_n(svals.begin() + static_cast<std::ptrdiff_t>(k * comps), comps,
                        out.begin() + static_cast<std::ptrdiff_t>(std::size_t{sidx[k]} * comps));
        }
    }
    return out;
}

}  // namespace

std::uint32_t type_components(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        case TINYGLTF_TYPE_MAT2: return 4;
        case TINYGLTF_TYPE_MAT3: return 9;
        case TINYGLTF_TYPE_MAT4: return 16;
        default: return 0;
    }
}

std::uint32_t component_size(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_INT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        case TINYGLTF_COMPONENT_TYPE_DOUBLE: return 8;
        default: return 0;
    }
}

Expected<AccessorData> read_accessor(const Document& doc, int index, const std::string& reference) {
    std::uint32_t comps = 0;
    auto values = read_typed<float>(doc, index, reference, comps);
    if (!values) return values.error();
    AccessorData data;
    data.components = comps;
    data.count = comps == 0 ? 0 : static_cast<std::uint32_t>(values->size() / comps);
    data.values = std::move(*values);
    return data;
}

Expected<std::vector<std::uint32_t>> read_indices(const Document& doc, int index, const std::string& reference) {
    const auto& m = doc.model;
    if (index >= 0 && static_cast<std::size_t>(index) < m.accessors.size()) {
        const auto& a = m.accessors[static_cast<std::size_t>(index)];
        const bool ok_type = a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                             a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
                             a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
        if (!ok_type || a.type != TINYGLTF_TYPE_SCALAR || a.normalized) {
            return diag::error("INVALID_INDEX_ACCESSOR", doc.file, acc_ptr(index),
                               "an index accessor must be SCALAR unsigned byte, short or int, not normalized");
        }
    }
    std::uint32_t comps = 0;
    return read_typed<std::uint32_t>(doc, index, reference, comps);
}

std::uint64_t zero_non_finite(AccessorData& data) {
    std::uint64_t bad = 0;
    for (auto& v : data.values) {
        if (!std::isfinite(v)) {
            v = 0.0f;
            ++bad;
        }
    }
    return bad;
}

}  // namespace verve::gl_asset_gen
