// The data checks: every element of every accessor the validator can read (from the JSON's
// buffers, or from a model after Draco / meshopt decoding), against its declared bounds and what
// its uses require.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <type_traits>

#include <tbb/parallel_for.h>

#include "validate_elements.h"

namespace verve::gl_asset_gen::validation {
namespace {

// Issues of one kind reported per accessor at most (a corrupt buffer can hold millions).
constexpr std::size_t kMaxPerAccessor = 10000;

// |v| of components [first, first + n) of element e.
template <class E>
double length(const E& el, std::uint64_t e, std::uint32_t first, std::uint32_t n) {
    double s = 0;
    for (std::uint32_t c = first; c < first + n; ++c) {
        const double x = el.at(e, c).value;
        s += x * x;
    }
    return std::sqrt(s);
}

// How far from 1 a unit vector's length may be: float data is exact to ~1e-7 per component, a
// quantized one to half a step (1/127 for bytes).
double unit_tolerance(const AccessorView& v) {
    switch (v.component_type) {
        case 5126: return 5e-4;
        case 5120:
        case 5121: return 2.0 / 127.0;
        default: return 2.0 / 32767.0;
    }
}

template <class E>
void compare_bounds(const E& el, const std::vector<double>& lo, const std::vector<double>& hi,
                    const std::vector<double>& lo_v, const std::vector<double>& hi_v, Issues& issues);

// The per-component extremes of an accessor of N components without column padding, in one pass
// in its stored type T. False when a value is not finite.
template <class T, std::uint32_t N>
bool plain_extremes(const AccessorView& v, double* lo, double* hi) {
    T tlo[N], thi[N];
    for (std::uint32_t c = 0; c < N; ++c) {
        tlo[c] =
            std::numeric_limits<T>::has_infinity ? std::numeric_limits<T>::infinity() : std::numeric_limits<T>::max();
        thi[c] = std::numeric_limits<T>::has_infinity ? -std::numeric_limits<T>::infinity()
                                                      : std::numeric_limits<T>::lowest();
    }
    bool finite = true;
    for (std::uint64_t e = 0; e < v.count; ++e) {
        const std::uint8_t* p = v.data + e * v.stride;
        for (std::uint32_t c = 0; c < N; ++c) {
            T x;
            std::memcpy(&x, p + c * sizeof(T), sizeof(T));
            if constexpr (std::is_floating_point_v<T>) finite = finite && std::isfinite(x);
            tlo[c] = std::min(tlo[c], x);
            thi[c] = std::max(thi[c], x);
        }
    }
    for (std::uint32_t c = 0; c < N; ++c) lo[c] = tlo[c], hi[c] = thi[c];
    return finite;
}

// plain_extremes for the accessor's component count; false too for layouts it does not cover
// (padded matrix columns), which the general path reads.
template <class T>
bool plain_extremes(const AccessorView& v, double* lo, double* hi) {
    if (v.column_stride != 0) return false;
    switch (v.components) {
        case 1: return plain_extremes<T, 1>(v, lo, hi);
        case 2: return plain_extremes<T, 2>(v, lo, hi);
        case 3: return plain_extremes<T, 3>(v, lo, hi);
        case 4: return plain_extremes<T, 4>(v, lo, hi);
        case 9: return plain_extremes<T, 9>(v, lo, hi);
        case 16: return plain_extremes<T, 16>(v, lo, hi);
        default: return false;
    }
}

template <class E>
void bounds_and_floats(const E& el, Issues& issues) {
    const AccessorView& v = el.view();
    const std::uint32_t n = v.components;
    std::vector<double> lo(n, INFINITY), hi(n, -INFINITY), lo_v(n, INFINITY), hi_v(n, -INFINITY);
    // Plain vectors (most of any asset's bytes): one pass in the stored type.
    if (plain_extremes<typename E::Type>(v, lo.data(), hi.data())) {
        for (std::uint32_t c = 0; c < n; ++c) {
            lo_v[c] = v.normalized ? E::normalize(lo[c]) : lo[c];  // normalization is monotonic
            hi_v[c] = v.normalized ? E::normalize(hi[c]) : hi[c];
        }
        return compare_bounds(el, lo, hi, lo_v, hi_v, issues);
    }
    std::fill(lo.begin(), lo.end(), INFINITY);
    std::fill(hi.begin(), hi.end(), -INFINITY);
    std::size_t invalid = 0;
    for (std::uint64_t e = 0; e < v.count; ++e) {
        for (std::uint32_t c = 0; c < n; ++c) {
            const Component x = el.at(e, c);
            if (!std::isfinite(x.raw)) {
                // Every one is reported: the report aggregates them (validate_asset.cpp), and a
                // count far beyond what the report keeps stops the scan.
                issues.add("ACCESSOR_INVALID_FLOAT", v.pointer,
                           "Accessor element at index " + std::to_string(e * n + c) + " is " + num(x.raw) + ".");
                if (++invalid > kMaxPerAccessor) return;
                continue;
            }
            lo[c] = std::min(lo[c], x.raw);
            hi[c] = std::max(hi[c], x.raw);
            lo_v[c] = std::min(lo_v[c], x.value);
            hi_v[c] = std::max(hi_v[c], x.value);
        }
    }
    compare_bounds(el, lo, hi, lo_v, hi_v, issues);
}

// The declared min/max against the actual per-component extremes (raw and normalized).
template <class E>
void compare_bounds(const E& el, const std::vector<double>& lo, const std::vector<double>& hi,
                    const std::vector<double>& lo_v, const std::vector<double>& hi_v, Issues& issues) {
    const AccessorView& v = el.view();
    const std::uint32_t n = v.components;
    if (v.count == 0) return;
    // Declared bounds are compared in the component type's precision: floats as float; integers
    // exactly, in the stored domain or (normalized) the normalized one, whichever the file used.
    auto same = [&](double declared, double actual, double actual_norm) {
        if (v.component_type == 5126) return static_cast<float>(declared) == static_cast<float>(actual);
        if (declared == actual) return true;
        return v.normalized && std::fabs(declared - actual_norm) <= 1e-6;
    };
    for (int which = 0; which < 2; ++which) {
        const auto& declared = which == 0 ? v.min : v.max;
        if (!declared) continue;
        for (std::uint32_t c = 0; c < n; ++c) {
            if (!std::isfinite(lo[c])) continue;  // no finite element
            const double d = (*declared)[c];
            const double actual = which == 0 ? lo[c] : hi[c];
            const double actual_n = which == 0 ? lo_v[c] : hi_v[c];
            if (same(d, actual, actual_n)) continue;
            const std::string p = v.pointer + (which == 0 ? "/min/" : "/max/") + std::to_string(c);
            const bool outside =
                which == 0 ? (actual < d && !(v.normalized && actual_n >= d - 1e-6))
                           : (actual > d && !(v.normalized && actual_n <= d + 1e-6) &&
                              !(v.component_type == 5126 && static_cast<float>(actual) <= static_cast<float>(d)));
            const bool inside_min =
                which == 0 && v.component_type == 5126 && static_cast<float>(actual) >= static_cast<float>(d);
            if (which == 0 && !inside_min && outside) {
                std::uint64_t k = 0;
                for (std::uint64_t e = 0; e < v.count; ++e)
                    k += el.at(e, c).raw < d && static_cast<float>(el.at(e, c).raw) < static_cast<float>(d);
                issues.add("ACCESSOR_ELEMENT_OUT_OF_MIN_BOUND", p,
                           "Accessor contains " + std::to_string(k) + " element(s) less than declared minimum value " +
                               num(d) + ".");
            } else if (which == 1 && outside) {
                std::uint64_t k = 0;
                for (std::uint64_t e = 0; e < v.count; ++e)
                    k += el.at(e, c).raw > d && static_cast<float>(el.at(e, c).raw) > static_cast<float>(d);
                issues.add("ACCESSOR_ELEMENT_OUT_OF_MAX_BOUND", p,
                           "Accessor contains " + std::to_string(k) +
                               " element(s) greater than declared maximum value " + num(d) + ".");
            }
            issues.add(which == 0 ? "ACCESSOR_MIN_MISMATCH" : "ACCESSOR_MAX_MISMATCH", p,
                       std::string("Declared ") + (which == 0 ? "minimum" : "maximum") + " value for this component (" +
                           num(d) + ") does not match actual " + (which == 0 ? "minimum" : "maximum") + " (" +
                           num(actual) + ").");
        }
    }
}

template <class E>
void use_checks(const E& el, const AccessorUse& u, Issues& issues) {
    const AccessorView& v = el.view();
    using K = AccessorUse::Kind;
    const std::size_t first_issue = issues.list().size();
    const auto full = [&] { return issues.list().size() - first_issue >= kMaxPerAccessor; };
    switch (u.kind) {
        case K::Indices: {
            const double restart = v.component_type == 5121 ? 255.0 : v.component_type == 5123 ? 65535.0 : 4294967295.0;
            // Almost every index buffer is clean: one branch-free pass says so.
            bool clean = true;
            for (std::uint64_t e = 0; e < v.count; ++e) {
                const double x = el.at(e, 0).raw;
                clean &= x != restart && x < static_cast<double>(u.vertex_count);
            }
            if (clean) break;
            for (std::uint64_t e = 0; e < v.count; ++e) {
                if (full()) return;
                const double x = el.at(e, 0).raw;
                if (x == restart) {
                    issues.add("ACCESSOR_INDEX_PRIMITIVE_RESTART", u.pointer,
                               "Indices accessor contains primitive restart value (" +
                                   std::to_string(static_cast<std::uint64_t>(x)) + ") at index " + std::to_string(e) +
                                   ".");
                } else if (x >= static_cast<double>(u.vertex_count)) {
                    issues.add("ACCESSOR_INDEX_OOB", u.pointer,
                               "Indices accessor element at index " + std::to_string(e) + " has value " +
                                   std::to_string(static_cast<std::uint64_t>(x)) +
                                   " that is greater than the maximum vertex index available (" +
                                   std::to_string(u.vertex_count == 0 ? 0 : u.vertex_count - 1) + ").");
                }
            }
            break;
        }
        case K::Normal:
        case K::Tangent: {
            if (v.components < 3) break;
            const double tol = unit_tolerance(v);
            for (std::uint64_t e = 0; e < v.count; ++e) {
                if (full()) return;
                const double len = length(el, e, 0, 3);
                const std::uint64_t first = e * v.components;
                if (u.kind == K::Tangent && v.components == 4) {
                    const double w = el.at(e, 3).value;
                    if (w != 1.0 && w != -1.0) {
                        issues.add("ACCESSOR_INVALID_SIGN", u.pointer,
                                   "Vector3 with sign at accessor indices " + std::to_string(first) + ".." +
                                       std::to_string(first + 3) + " has invalid w component: " + num(w) +
                                       ". Must be 1.0 or -1.0.");
                    }
                }
                if (std::isfinite(len) && std::fabs(len - 1.0) > tol) {
                    issues.add("ACCESSOR_VECTOR3_NON_UNIT", u.pointer,
                               "Vector3 at accessor indices " + std::to_string(first) + ".." +
                                   std::to_string(first + 2) + " is not of unit length: " + num(len) + ".");
                }
            }
            break;
        }
        case K::Color:
            if (v.component_type != 5126) break;
            for (std::uint64_t e = 0; e < v.count; ++e) {
                if (full()) return;
                for (std::uint32_t c = 0; c < v.components; ++c) {
                    const double x = el.at(e, c).value;
                    if (x < 0 || x > 1) {
                        issues.add("ACCESSOR_NON_CLAMPED", u.pointer,
                                   "Accessor element at index " + std::to_string(e * v.components + c) +
                                       " is not clamped to 0..1 range: " + num(x) + ".");
                    }
                }
            }
            break;
        case K::Weights:
            for (std::uint64_t e = 0; e < v.count; ++e) {
                if (full()) return;
                for (std::uint32_t c = 0; c < v.components; ++c) {
                    const double x = el.at(e, c).value;
                    if (x < 0) {
                        issues.add("ACCESSOR_WEIGHTS_NEGATIVE", u.pointer,
                                   "Weights accessor element at index " + std::to_string(e * v.components + c) +
                                       " (component index " + std::to_string(c) + ") has negative value " + num(x) +
                                       ".");
                    }
                }
            }
            break;
        case K::AnimationInput: {
            double prev = -INFINITY;
            for (std::uint64_t e = 0; e < v.count; ++e) {
                if (full()) return;
                const double x = el.at(e, 0).value;
                if (e == 0 && x < 0) {
                    issues.add("ACCESSOR_ANIMATION_INPUT_NEGATIVE", u.pointer,
                               "Animation input accessor element at index 0 is negative: " + num(x) + ".");
                }
                if (e > 0 && x <= prev) {
                    issues.add("ACCESSOR_ANIMATION_INPUT_NON_INCREASING", u.pointer,
                               "Animation input accessor element at index " + std::to_string(e) +
                                   " is less than or equal to previous: " + num(x) + " <= " + num(prev) + ".");
                }
                prev = x;
            }
            break;
        }
        case K::AnimationRotation:
        case K::InstanceRotation: {
            if (v.components != 4) break;
            const double tol = unit_tolerance(v);
            for (std::uint64_t e = 0; e < v.count; ++e) {
                if (full()) return;
                if (u.cubic && e % 3 != 1) continue;  // tangents need not be unit
                const double len = length(el, e, 0, 4);
                if (!std::isfinite(len) || std::fabs(len - 1.0) <= tol) continue;
                const std::uint64_t first = e * 4;
                if (u.kind == K::AnimationRotation) {
                    issues.add("ACCESSOR_ANIMATION_SAMPLER_OUTPUT_NON_NORMALIZED_QUATERNION", u.pointer,
                               "Animation sampler output accessor element at indices " + std::to_string(first) + ".." +
                                   std::to_string(first + 3) + " is not of unit length: " + num(len) + ".");
                } else {
                    issues.add("ROTATION_NON_UNIT", u.pointer,
                               "Instance rotation at accessor indices " + std::to_string(first) + ".." +
                                   std::to_string(first + 3) + " is not of unit length: " + num(len) + ".");
                }
            }
            break;
        }
        case K::InverseBindMatrices: check_inverse_bind_matrices(v, u, issues); break;
    }
}

}  // namespace

void check_accessor_data(const std::vector<AccessorView>& views, const std::vector<AccessorUse>& uses, Issues& issues) {
    std::map<std::size_t, const AccessorView*> by_index;
    for (const auto& v : views) by_index[v.index] = &v;
    // Each accessor and each use is checked on its own (in parallel: this pass reads every value of
    // the asset), into its own list; the lists are appended in order, so the report does not
    // depend on the thread count.
    std::vector<Issues> per_view(views.size(), Issues(issues.file()));
    tbb::parallel_for(std::size_t{0}, views.size(), [&](std::size_t i) {
        if (views[i].data == nullptr) return;
        with_elements(views[i], [&](const auto& el) { bounds_and_floats(el, per_view[i]); });
    });
    // An accessor used twice the same way (one colour accessor as COLOR_0 and COLOR_1) is checked
    // at its first use, as glTF-Validator reports it once. Indices differ per use (the vertex count).
    std::vector<bool> repeated(uses.size(), false);
    std::set<std::pair<std::size_t, int>> seen;
    for (std::size_t i = 0; i < uses.size(); ++i) {
        if (uses[i].kind == AccessorUse::Kind::Indices) continue;
        const int how = static_cast<int>(uses[i].kind) * 2 + (uses[i].cubic ? 1 : 0);
        repeated[i] = !seen.insert({uses[i].accessor, how}).second;
    }
    std::vector<Issues> per_use(uses.size(), Issues(issues.file()));
    tbb::parallel_for(std::size_t{0}, uses.size(), [&](std::size_t i) {
        if (repeated[i]) return;
        const auto it = by_index.find(uses[i].accessor);
        if (it == by_index.end() || it->second->data == nullptr) return;
        with_elements(*it->second, [&](const auto& el) { use_checks(el, uses[i], per_use[i]); });
    });
    for (auto* lists : {&per_view, &per_use}) {
        for (auto& l : *lists) {
            for (auto& d : l.list()) issues.list().push_back(std::move(d));
        }
    }
}

}  // namespace verve::gl_asset_gen::validation
