// Conformance of `gl_asset_gen validate` against glTF-Validator: every fixture of
// ../shared/corpus/validator/test/ carries upstream's expected report (.report.json). Printed: per
// issue code we implement, how many fixtures upstream flags with it and how many we flag.
// Asserted over all fixtures: no Error on a fixture whose expected report has none; at least 95%
// of the fixtures whose expected report has an Error of a code we implement get that code from
// us; no exception; every fixture upstream flags with one of the skin, animation, image, node and
// unused-object codes gets it from us. Printed: the fixtures whose Error set (code and pointer) is
// exactly upstream's, and how the others differ. And the compiler agrees: it refuses every fixture
// the validator finds an Error in (but those tolerance_reason() tolerates; with --strict, every
// one), and what it reports under a validator code (or its compile_code alias) the validator
// reported too.
#include <catch2/catch.hpp>

#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

#include "corpus.h"
#include "verve/gl_asset_gen/load/load.h"
#include "verve/gl_asset_gen/output/validation_report.h"
#include "verve/gl_asset_gen/validate/validate.h"

using namespace verve::gl_asset_gen;
namespace fs = std::filesystem;

namespace {

struct Fixture {
    fs::path path;
    std::set<std::string> expected_errors, expected_all;
    std::set<std::string> expected_error_places;  // "CODE pointer" (or "CODE @offset") of every Error
};

std::string place(const std::string& code, const std::string& pointer, std::optional<std::uint64_t> offset) {
    return code + " " + (pointer.empty() && offset ? "@" + std::to_string(*offset) : pointer);
}

std::vector<Fixture> fixtures() {
    std::vector<Fixture> out;
    const fs::path root = test::corpus() / "validator/test";
    for (const auto& e : fs::recursive_directory_iterator(root)) {
        const std::string name = e.path().string();
        const std::string suffix = ".report.json";
        if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
            continue;
        Fixture f;
        f.path = name.substr(0, name.size() - suffix.size());
        if (!fs::exists(f.path)) continue;
        std::ifstream in(name);
        const auto report = nlohmann::json::parse(in);
        for (const auto& m : report["issues"]["messages"]) {
            f.expected_all.insert(m["code"].get<std::string>());
            if (m["severity"] != 0) continue;
            f.expected_errors.insert(m["code"].get<std::string>());
            std::optional<std::uint64_t> offset;
            if (m.contains("offset")) offset = m["offset"].get<std::uint64_t>();
            f.expected_error_places.insert(place(m["code"], m.value("pointer", std::string()), offset));
        }
        out.push_back(std::move(f));
    }
    std::sort(out.begin(), out.end(), [](const Fixture& a, const Fixture& b) { return a.path < b.path; });
    return out;
}

}  // namespace

TEST_CASE("validate conformance: glTF-Validator's fixtures and expected reports", "[conformance][validate]") {
    VERVE_REQUIRE_CORPUS("validator/test");
    const auto all = fixtures();
    REQUIRE(all.size() > 300);
    std::set<std::string> implemented;
    for (auto c : validator_codes()) implemented.insert(std::string(c));

    std::map<std::string, std::pair<std::size_t, std::size_t>> per_code;  // code -> (upstream, ours)
    std::map<std::string, std::size_t> per_code_matched;                  // code -> fixtures both flag with it
    std::size_t with_error = 0, matched = 0, clean = 0, exact = 0;
    std::vector<std::string> false_errors, missed, failures, inexact;
    ValidateOptions every_message;
    every_message.aggregate = false;
    for (const auto& f : all) {
        const std::string rel = fs::relative(f.path, test::corpus() / "validator/test").string();
        std::set<std::string> ours, ours_errors, ours_places;
        try {
            verve::diag::Reporter io;
            const auto report = validate_file(f.path, every_message, io);
            if (!report) {
                failures.push_back(rel + ": could not be read");
                continue;
            }
            for (const auto& i : report->issues) {
                const auto& d = i.diagnostic;
                ours.insert(d.code);
                if (d.severity != verve::diag::Severity::Error) continue;
                ours_errors.insert(d.code);
                ours_places.insert(place(d.code, d.pointer, d.offset));
            }
        } catch (const std::exception& e) {
            failures.push_back(rel + ": " + e.what());
            continue;
        }
        if (ours_places == f.expected_error_places) {
            ++exact;
        } else {
            std::string diff;
            for (const auto& e : f.expected_error_places)
                if (!ours_places.count(e)) diff += " -" + e;
            for (const auto& e : ours_places)
                if (!f.expected_error_places.count(e)) diff += " +" + e;
            inexact.push_back(rel + ":" + diff);
        }
        for (const auto& c : f.expected_all) {
            if (implemented.count(c)) ++per_code[c].first;
        }
        for (const auto& c : ours) {
            ++per_code[c].second;
            if (f.expected_all.count(c)) ++per_code_matched[c];
        }
        if (f.expected_errors.empty()) {
            ++clean;
            if (!ours_errors.empty()) false_errors.push_back(rel + ": " + *ours_errors.begin());
        }
        std::set<std::string> wanted;
        for (const auto& c : f.expected_errors) {
            if (implemented.count(c)) wanted.insert(c);
        }
        if (!wanted.empty()) {
            ++with_error;
            bool hit = false;
            for (const auto& c : wanted) hit = hit || ours_errors.count(c) > 0;
            if (hit)
                ++matched;
            else
                missed.push_back(rel + ": expected " + *wanted.begin());
        }
    }
    std::cout << "\nvalidate conformance: " << all.size() << " fixtures; per implemented code, fixtures flagged by "
              << "upstream / by us:\n";
    for (const auto& [code, n] : per_code) {
        if (implemented.count(code)) std::cout << "  " << code << " " << n.first << " / " << n.second << "\n";
    }
    std::cout << "  fixtures with an Error of an implemented code: " << with_error << ", matched " << matched
              << "; fixtures without an Error: " << clean << ", given an Error by us: " << false_errors.size() << "\n";
    std::cout << "  fixtures with upstream's exact Error set (code and pointer): " << exact << " of " << all.size()
              << "\n";
    for (const auto& m : inexact) std::cout << "  differs (-upstream only, +ours only):" << m << "\n";
    for (const auto& m : missed) std::cout << "  missed: " << m << "\n";
    for (const auto& m : false_errors) std::cout << "  false error: " << m << "\n";

    CHECK(failures.empty());
    for (const auto& m : failures) UNSCOPED_INFO(m);
    CHECK(false_errors.empty());
    REQUIRE(with_error > 0);
    CHECK(static_cast<double>(matched) >= 0.95 * static_cast<double>(with_error));
    // The skin, animation, influence, unused-object and image-header checks: every fixture upstream flags with
    // one of these codes, we flag with it too (whatever the severity).
    for (const char* code : {"SKIN_IBM_INVALID_FORMAT",
                             "INVALID_IBM_ACCESSOR_COUNT",
                             "SKIN_NO_COMMON_ROOT",
                             "SKIN_SKELETON_INVALID",
                             "NODE_SKIN_NO_SCENE",
                             "NODE_SKIN_WITH_NON_SKINNED_MESH",
                             "NODE_SKINNED_MESH_WITHOUT_SKIN",
                             "NODE_SKINNED_MESH_LOCAL_TRANSFORMS",
                             "NODE_SKINNED_MESH_PARENT_TRANSFORMS",
                             "NODE_SKINNED_MESH_NON_ROOT",
                             "ANIMATION_CHANNEL_TARGET_NODE_MATRIX",
                             "ANIMATION_CHANNEL_TARGET_NODE_SKIN",
                             "ANIMATION_CHANNEL_TARGET_NODE_WEIGHTS_NO_MORPHS",
                             "ANIMATION_DUPLICATE_TARGETS",
                             "ANIMATION_SAMPLER_INPUT_ACCESSOR_INVALID_FORMAT",
                             "ANIMATION_SAMPLER_INPUT_ACCESSOR_TOO_FEW_ELEMENTS",
                             "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT",
                             "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT",
                             "ACCESSOR_INVALID_IBM",
                             "ACCESSOR_JOINTS_INDEX_OOB",
                             "ACCESSOR_JOINTS_INDEX_DUPLICATE",
                             "ACCESSOR_JOINTS_USED_ZERO_WEIGHT",
                             "ACCESSOR_WEIGHTS_NON_NORMALIZED",
                             "UNUSED_OBJECT",
                             "IMAGE_NPOT_DIMENSIONS",
                             "IMAGE_DATA_INVALID",
                             "NODE_EMPTY",
                             "NODE_MATRIX_DEFAULT",
                             "NODE_MATRIX_NON_TRS"}) {
        INFO(code);
        CHECK(implemented.count(code) == 1);
        CHECK(per_code[code].first > 0);
        CHECK(per_code_matched[code] == per_code[code].first);
    }
}

TEST_CASE("validate conformance: the compiler refuses what the validator finds an Error in",
          "[conformance][validate]") {
    VERVE_REQUIRE_CORPUS("validator/test");
    std::set<std::string> implemented;
    for (auto c : validator_codes()) implemented.insert(std::string(c));
    std::size_t refused = 0, tolerated_only = 0, compiled_past = 0;
    Options strict;
    strict.strict = true;
    for (const auto& f : fixtures()) {
        const std::string rel = fs::relative(f.path, test::corpus() / "validator/test").string();
        INFO(rel);
        verve::diag::Reporter io;
        const auto report = validate_file(f.path, ValidateOptions{}, io);
        REQUIRE(report);
        std::set<std::string> validator_codes_seen;
        bool fatal = false;  // an Error the compiler does not tolerate
        bool any_error = false;
        for (const auto& i : report->issues) {
            if (i.diagnostic.severity == verve::diag::Severity::Error) {
                any_error = true;
                fatal = fatal || tolerance_reason(i.diagnostic) == nullptr;
                validator_codes_seen.insert(i.diagnostic.code);
                validator_codes_seen.insert(compile_code(i.diagnostic));
            }
        }
        verve::diag::Reporter r;
        LoadFailure failure;
        auto doc = load(f.path, r, failure);
        if (doc) validate(*doc, r);
        if (fatal) {
            CHECK(r.has_errors());
            ++refused;
        } else if (any_error) {
            ++tolerated_only;
            compiled_past += r.has_errors() ? 0 : 1;
        }
        // --strict refuses every Error the validator finds.
        if (any_error) {
            verve::diag::Reporter rs;
            auto strict_doc = load(f.path, strict, rs, failure);
            if (strict_doc) validate(*strict_doc, rs, true);
            CHECK(rs.has_errors());
        }
        // What the compiler reports under a validator code (or alias), the validator reported too.
        for (const auto& d : r.diagnostics()) {
            if (d.severity != verve::diag::Severity::Error) continue;
            const bool validator_code = implemented.count(d.code) > 0 || d.code == "BadTexIndex" ||
                                        d.code == "MissingTexCoord" || d.code == "NonFiniteTransform";
            if (validator_code && d.code != "UNSUPPORTED_EXTENSION") CHECK(validator_codes_seen.count(d.code) == 1);
        }
    }
    std::cout << "\ncompiler vs validator: " << refused << " fixtures refused for an untolerated Error; "
              << tolerated_only << " with tolerated Errors only, " << compiled_past
              << " of them loaded and validated without an error (the rest fail for a reason of the compiler's own)\n";
    CHECK(refused > 140);  // 147 of the 243 fixtures with an Error (2026-12-20); the others only have tolerated ones
    CHECK(tolerated_only > 0);
}

TEST_CASE("validate: Draco and meshopt data are checked after decoding", "[conformance][validate]") {
    VERVE_REQUIRE_CORPUS("models/compressed");
    for (const char* name : {"BoxDraco.gltf", "BoxMeshopt.gltf", "BoxMeshopt.glb"}) {
        INFO(name);
        verve::diag::Reporter io;
        const auto report = validate_file(test::corpus() / "models/compressed" / name, ValidateOptions{}, io);
        REQUIRE(report);
        CHECK(report->errors == 0);
        CHECK(report->decoded_accessors > 0);
    }
}
